#pragma once
// The names of the derivative a minimum-derivative trajectory minimises, in one place:
// order 2 "acc" (minimum acceleration), 3 "jerk", 4 "snap". Waypoint files, the command
// line and the Python module all read and write orders through these.
#include <string>
#include <string_view>

namespace flatflight::trajectory {

// "acc" (or "acceleration") -> 2, "jerk" -> 3, "snap" -> 4, for orders in [min_order,
// max_order]; InputError(field, "expected acc, jerk or snap, got '...'") otherwise.
int order_from_name(std::string_view name, const std::string& field = "order", int min_order = 2,
                    int max_order = 4);

// 2 -> "acc", 3 -> "jerk", 4 -> "snap"; "order N" for any other N.
std::string order_name(int order);

// 2 -> "acceleration", 3 -> "jerk", 4 -> "snap": the derivative minimised.
std::string order_derivative(int order);

// 2 -> "minimum acceleration", 3 -> "minimum jerk", 4 -> "minimum snap" (for messages).
std::string order_words(int order);

}  // namespace flatflight::trajectory
