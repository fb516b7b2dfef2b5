#include <gtest/gtest.h>

#include "version.hpp"

TEST(Version, IsSemantic) {
  EXPECT_EQ(chutepost::version().find('.'), 1u);
}
