// vkisect: segment and ray intersections on Vulkan compute shaders.
#pragma once

#include <vkisect/context.hpp>
#include <vkisect/error.hpp>
#include <vkisect/query_options.hpp>
#include <vkisect/seg2d.hpp>
#include <vkisect/segtri.hpp>
#include <vkisect/record.hpp>
#include <vkisect/scene.hpp>
#include <vkisect/version.hpp>
