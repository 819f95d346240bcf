// A math expression in one variable, such as x(s) of a parametric curve or r(l) of a width (muparser).
#pragma once

#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace mu {
class Parser;
}

namespace tubeswarm {

struct ExpressionError : std::runtime_error {
  ExpressionError(const std::string& message, int position)
      : std::runtime_error(message), position(position) {}
  int position;  // 0-based character offset in the expression
};

// The expression language is muparser's (docs/scene-format.md, "Expressions"): + - * / ^, comparisons,
// && ||, the ternary c ? a : b, sin cos tan asin acos atan sinh cosh tanh exp ln log log2 log10 sqrt abs
// sign rint, min max sum avg of any number of arguments. Errors name what went wrong in the author's terms:
// an unknown name lists the names allowed there, `if(` points to the ternary.
class Expression {
 public:
  // Compiles `text` with the free variable `variable` and the named constants; throws ExpressionError.
  Expression(const std::string& text, const std::string& variable,
             const std::vector<std::pair<std::string, double>>& constants = {});
  ~Expression();
  Expression(Expression&&) noexcept;
  Expression& operator=(Expression&&) noexcept;

  double operator()(double value) const;

 private:
  std::unique_ptr<mu::Parser> parser_;
  std::unique_ptr<double> variable_;
  std::vector<std::string> names_;  // the variable and the constants, for messages
};

// The value of a constant expression (numbers, pi, e, the operators and functions above), such as 2*pi;
// throws ExpressionError.
double constant_expression(const std::string& text);

}  // namespace tubeswarm
