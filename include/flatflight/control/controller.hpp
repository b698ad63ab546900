#pragma once
// What a controller is, once: anything with
//   model::Command compute(const model::State&, const Reference&) const
// (GeometricController, HoverController, AttitudeController, MotorLagCompensated<C>,
// RotorSpeedHold, AnyController). A controller copies what it needs from the vehicle when it
// is built and keeps no hidden state, so compute() is const and may run on several threads.
// The one stateful piece of control, the Sequencer (sequencer.hpp), is not a Controller: it
// is what a simulated vehicle runs instead of a controller and a reference.
#include <concepts>
#include <memory>
#include <type_traits>
#include <utility>

#include "flatflight/control/reference.hpp"
#include "flatflight/model/state.hpp"

namespace flatflight::control {

template <class C>
concept Controller = requires(const C& c, const model::State& s, const Reference& r) {
  { c.compute(s, r) } -> std::same_as<model::Command>;
};

// Owns any Controller behind one type, for what holds different controllers side by side
// (simulator agents, sequencer phases, Monte Carlo batches, the CLI's choice). Copies share
// the one immutable controller (shared ownership; nothing to keep alive by hand). compute()
// is one virtual call and does not allocate. A default-constructed AnyController is empty
// (false in a boolean context) and must not be called.
class AnyController {
 public:
  AnyController() = default;
  template <Controller C>
  requires(!std::same_as<std::remove_cvref_t<C>, AnyController>)
      AnyController(C controller)  // NOLINT(google-explicit-constructor): any Controller converts
      : impl_(std::make_shared<const Holder<C>>(std::move(controller))) {}

  model::Command compute(const model::State& state, const Reference& reference) const {
    return impl_->compute(state, reference);
  }
  explicit operator bool() const { return impl_ != nullptr; }

 private:
  struct Interface {
    virtual ~Interface() = default;
    virtual model::Command compute(const model::State&, const Reference&) const = 0;
  };
  template <class C>
  struct Holder final : Interface {
    explicit Holder(C c) : controller(std::move(c)) {}
    model::Command compute(const model::State& s, const Reference& r) const override {
      return controller.compute(s, r);
    }
    C controller;
  };
  std::shared_ptr<const Interface> impl_;
};

// Open loop: the same rotor speeds whatever the state and the reference.
class RotorSpeedHold {
 public:
  explicit RotorSpeedHold(const model::RotorVector& speeds) : speeds_(speeds) {}
  model::Command compute(const model::State&, const Reference&) const {
    return model::Command::speeds(speeds_);
  }

 private:
  model::RotorVector speeds_;
};

}  // namespace flatflight::control
