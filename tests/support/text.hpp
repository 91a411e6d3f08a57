#pragma once
// Text edits of test inputs (tests/support).
#include <gtest/gtest.h>

#include <string>

namespace arplace::test {

/// `text` with its first `from` replaced by `to`; a test failure (and `text` unchanged) when `from`
/// does not occur, so a case that edits nothing cannot pass by accident.
inline std::string replacedOnce(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "'" << from << "' is not in the text";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

}  // namespace arplace::test
