#include "metrics/symmetry.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace posebench {
namespace {

TEST(Symmetry, Presets) {
  const ObjectClasses classes = ObjectClasses::Ycbv();
  EXPECT_TRUE(ParseSymmetricSet("none", classes).objects.empty());
  EXPECT_EQ(ParseSymmetricSet("densefusion", classes).objects.size(), 5u);
  const SymmetricSet bop = ParseSymmetricSet("bop", classes);
  EXPECT_EQ(bop.objects.size(), 8u);
  EXPECT_TRUE(bop.Contains("025_mug"));
  for (const auto& name : bop.objects) EXPECT_TRUE(classes.IndexOf(name).has_value()) << name;
  for (const auto& name : ParseSymmetricSet("densefusion", classes).objects)
    EXPECT_TRUE(bop.Contains(name));
}

TEST(Symmetry, UserListAndErrors) {
  const ObjectClasses classes = ObjectClasses::Ycbv();
  const SymmetricSet custom = ParseSymmetricSet("024_bowl, 025_mug", classes);
  EXPECT_EQ(custom.name, "custom");
  EXPECT_EQ(custom.objects.size(), 2u);
  EXPECT_THROW(ParseSymmetricSet("024_bowl,teapot", classes), UsageError);
  EXPECT_THROW(ParseSymmetricSet(",", classes), UsageError);
}

}  // namespace
}  // namespace posebench
