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
};

}  // namespace tubeswarm
