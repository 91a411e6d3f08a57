#include <gtest/gtest.h>
TEST(Png, Placeholder) {}
