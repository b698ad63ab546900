#include "flatflight/trajectory/derivative_order.hpp"

#include "flatflight/error.hpp"

namespace flatflight::trajectory {

namespace {
struct OrderName {
  int order;
  const char* name;
  const char* derivative;
};
constexpr OrderName kOrders[] = {
    {2, "acc", "acceleration"}, {3, "jerk", "jerk"}, {4, "snap", "snap"}};
}  // namespace

int order_from_name(std::string_view name, const std::string& field, int min_order, int max_order) {
  std::string expected;
  for (const OrderName& o : kOrders) {
    if (o.order < min_order || o.order > max_order) continue;
    if (name == o.name || name == o.derivative) return o.order;
    expected += expected.empty() ? "" : ", ";
    expected += o.name;
  }
  const auto last = expected.rfind(", ");
  if (last != std::string::npos) expected.replace(last, 2, " or ");
  throw InputError(field, "expected " + expected + ", got '" + std::string(name) + "'");
}

std::string order_name(int order) {
  for (const OrderName& o : kOrders) {
    if (o.order == order) return o.name;
  }
  return "order " + std::to_string(order);
}

std::string order_derivative(int order) {
  for (const OrderName& o : kOrders) {
    if (o.order == order) return o.derivative;
  }
  return "derivative of order " + std::to_string(order);
}

std::string order_words(int order) {
  return "minimum " + order_derivative(order);
}

}  // namespace flatflight::trajectory
