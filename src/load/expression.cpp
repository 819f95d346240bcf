#include "load/expression.hpp"

#include <numbers>

#include <muParser.h>

namespace tubeswarm {

namespace {

// muparser's message, or a plainer one where the author's likely intent is known: a name that is not
// defined here (with the names that are), and if(), which muparser spells as the ternary.
ExpressionError explained(const mu::Parser::exception_type& e, const std::string& text, const std::vector<std::string>& names) {
  const std::string token = e.GetToken();
  const int position = static_cast<int>(e.GetPos());
  if (e.GetCode() == mu::ecUNASSIGNABLE_TOKEN && !token.empty() && (std::isalpha(static_cast<unsigned char>(token[0])) || token[0] == '_')) {
    if (token == "if")
      return ExpressionError("there is no if(): write the ternary 'condition ? a : b', such as 'l < 10 ? 1 : 2'", position);
    const size_t after = text.find_first_not_of(' ', static_cast<size_t>(position) + token.size());
    if (after != std::string::npos && text[after] == '(')
      return ExpressionError("unknown function '" + token + "' at position " + std::to_string(position) +
                                 ": the functions are sin, cos, tan, asin, acos, atan, sinh, cosh, tanh, exp, ln, log, "
                                 "log2, log10, sqrt, abs, sign, rint, min, max, sum and avg",
                             position);
    std::string list;
    for (size_t k = 0; k < names.size(); ++k)
      list += (k == 0 ? "" : k + 1 == names.size() ? " and " : ", ") + names[k];
    return ExpressionError("unknown name '" + token + "' at position " + std::to_string(position) +
                               (names.empty() ? std::string(": no names are defined here")
                                              : ": the names defined here are " + list),
                           position);
  }
  return ExpressionError(e.GetMsg(), position);
}

}  // namespace

Expression::Expression(const std::string& text, const std::string& variable,
                       const std::vector<std::pair<std::string, double>>& constants)
    : parser_(std::make_unique<mu::Parser>()), variable_(std::make_unique<double>(0.0)) {
  names_ = {variable};
  for (const auto& [name, value] : constants) names_.push_back(name);
  try {
    parser_->DefineVar(variable, variable_.get());
    for (const auto& [name, value] : constants) parser_->DefineConst(name, value);
    parser_->SetExpr(text);
    parser_->Eval();  // parses now, so a broken expression fails at load
  } catch (const mu::Parser::exception_type& e) {
    throw explained(e, parser_->GetExpr(), names_);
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
    throw explained(e, parser_->GetExpr(), names_);
  }
}

double constant_expression(const std::string& text) {
  mu::Parser parser;
  try {
    parser.DefineConst("pi", std::numbers::pi);
    parser.DefineConst("e", std::numbers::e);
    parser.SetExpr(text);
    return parser.Eval();
  } catch (const mu::Parser::exception_type& e) {
    throw explained(e, text, {"pi", "e"});
  }
}

}  // namespace tubeswarm
