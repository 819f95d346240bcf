#include "load/expression.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

namespace tubeswarm {
namespace {

std::string error_of(const std::string& text, const std::string& variable = "l") {
  try {
    Expression(text, variable, {{"L", 10.0}, {"pi", std::numbers::pi}});
  } catch (const ExpressionError& e) {
    return e.what();
  }
  return "";
}

TEST(Expression, TheTernaryIsTheLanguagesIf) {
  const Expression e("l < 10 ? 1 : 2", "l");
  EXPECT_EQ(e(5.0), 1.0);
  EXPECT_EQ(e(12.0), 2.0);
  EXPECT_NE(error_of("if(l < 10, 1, 2)").find("there is no if(): write the ternary"), std::string::npos);
}

TEST(Expression, AnUnknownNameListsTheNamesDefinedThere) {
  EXPECT_NE(error_of("1.5 + 0.1*x").find("unknown name 'x' at position 10: the names defined here are l, L and pi"),
            std::string::npos) << error_of("1.5 + 0.1*x");
  EXPECT_NE(error_of("foo(l)").find("unknown function 'foo'"), std::string::npos);
}

TEST(Expression, ConstantExpressionsKnowPiAndE) {
  EXPECT_DOUBLE_EQ(constant_expression("2*pi"), 2.0 * std::numbers::pi);
  EXPECT_DOUBLE_EQ(constant_expression("e^2"), std::numbers::e * std::numbers::e);
  EXPECT_DOUBLE_EQ(constant_expression("sqrt(2)/2"), std::sqrt(2.0) / 2.0);
  EXPECT_THROW(constant_expression("2*l"), ExpressionError);
}

}  // namespace
}  // namespace tubeswarm
