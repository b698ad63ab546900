// A user's program: hover the Crazyflie preset for one second open loop.
#include <flatflight/model/presets.hpp>
#include <flatflight/model/dynamics.hpp>

#include <cmath>
#include <cstdio>

int main() {
  const auto vehicle = flatflight::model::preset("crazyflie");
  auto state = flatflight::model::hover_state(vehicle);
  const auto command = flatflight::model::RotorSpeedCommand{state.rotor_speeds};
  for (int i = 0; i < 1000; ++i) {
    state = flatflight::model::step_rk4(vehicle, state, command, {}, 1e-3);
  }
  std::printf("z after 1 s of hover: %.3e m\n", state.position.z());
  return std::abs(state.position.z()) < 1e-9 ? 0 : 1;
}
