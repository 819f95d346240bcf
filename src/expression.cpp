#include "expression.hpp"

#include <muParser.h>

namespace tubeswarm {

Expression::Expression(const std::string& text, const std::string& variable,
                       const std::vector<std::pair<std::string, double>>& constants)
    : parser_(std::make_unique<mu::Parser>()), variable_(std::make_unique<double>(0.0)) {
  try {
    parser_->DefineVar(variable, variable_.get());
    for (const auto& [name, value] : constants) parser_->DefineConst(name, value);
    parser_->SetExpr(text);
    parser_->Eval();  // parses now, so a broken expression fails at load
  } catch (const mu::Parser::exception_type& e) {
    throw ExpressionError(e.GetMsg(), static_cast<int>(e.GetPos()));
  }
}

Expression::~Expression() = default;
Expression::Expression(Expression&&) noexcept = default;
Expression& Expression::operator=(Expression&&) noexcept = default;

double Expression::operator()(double value) const {
  *variable_ = value;
  try {
    return parser_->Eval();
  } catch (const mu::Parser::exception_type& e) {
    throw ExpressionError(e.GetMsg(), static_cast<int>(e.GetPos()));
  }
}

}  // namespace tubeswarm
