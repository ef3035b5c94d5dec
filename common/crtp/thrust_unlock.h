#pragma once

// The host's copy of the firmware's RPYT thrust lock.
//
// Source (Bitcraze firmware src/modules/src/crtp_commander_rpyt.c, crtpCommanderRpytDecodeSetpoint):
// `thrustLocked` is true at boot; a setpoint with thrust == 0 clears it; it is set again whenever an RPYT
// setpoint arrives while the commander's active priority is COMMANDER_PRIORITY_DISABLE (no setpoint source
// active; which events lead there, e.g. the supervisor's setpoint timeouts in supervisor.c, was not traced
// here). While locked, the firmware sends thrust 0 to the motors whatever the packet says.
//
// ThrustUnlock mirrors that rule on the host so that the sender knows what the copter will do: the state
// starts locked, Gate() turns every requested thrust into the thrust to send (0 while locked, which is itself
// the unlocking setpoint), and Relock() is called when the copter may have locked again (a link loss, a gap
// in setpoints longer than the firmware watchdog, a reconnect).

#include <cstdint>

namespace skyshield::crtp {

class ThrustUnlock {
 public:
  /// True until one setpoint with thrust 0 has been passed through Gate().
  bool locked() const { return locked_; }

  /// The thrust to put in the next RPYT setpoint for a requested `thrust`: 0 while locked (and that zero
  /// setpoint unlocks), `thrust` once unlocked. The caller must send every value Gate() returns, in order.
  uint16_t Gate(uint16_t thrust) {
    if (locked_) {
      locked_ = false;  // the zero-thrust setpoint about to be sent clears the firmware's lock
      return 0;
    }
    return thrust;
  }

  /// The copter may have locked again (link loss, watchdog): the next Gate() sends 0 first.
  void Relock() { locked_ = true; }

 private:
  bool locked_ = true;
};

}  // namespace skyshield::crtp
