# The viewer's window under Xvfb: `xvfb-run -a vkisect-view --frames 30` must
# open the window, present 30 frames and exit 0, the validation layer
# (VKISECT_VALIDATION=1 from the test's environment) silent.
#   cmake -DXVFB_RUN=... -DVIEWER=... [-DARGS=...] -P test_view_window.cmake
execute_process(
  COMMAND ${XVFB_RUN} -a -s "-screen 0 1280x1024x24" ${VIEWER} --frames 30 ${ARGS}
  RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 300)
message("${out}${err}")
if(NOT status EQUAL 0)
  message(FATAL_ERROR "vkisect-view under xvfb-run exited with ${status}")
endif()
if(NOT out MATCHES "presented 30 frames")
  message(FATAL_ERROR "vkisect-view did not say it presented 30 frames")
endif()
if("${out}${err}" MATCHES "validation")
  message(FATAL_ERROR "the validation layer reported something")
endif()
