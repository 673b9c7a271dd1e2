// One validated Vulkan context per test program; every test fails if the
// validation layer reported anything while it ran.
#pragma once

#include <vkisect/vkisect.hpp>

#include <gtest/gtest.h>

#include <memory>

namespace vkisect::test {

inline Context& shared_context()
{
    static std::unique_ptr<Context> context = [] {
        ContextOptions options;
        options.validation = true; // the layer must be installed, or every GPU test fails
        return std::make_unique<Context>(options);
    }();
    return *context;
}

class GpuTest : public ::testing::Test {
protected:
    void SetUp() override { messages_before_ = shared_context().validation_messages().size(); }
    void TearDown() override
    {
        std::vector<std::string> messages = shared_context().validation_messages();
        EXPECT_EQ(messages.size(), messages_before_) << "validation layer reported: "
                                                     << (messages.size() > messages_before_ ? messages[messages_before_] : "");
    }
    Context& context() { return shared_context(); }

private:
    size_t messages_before_ = 0;
};

} // namespace vkisect::test
