# common/util: the event loop (order, timers, deadline wake-ups, stop) and the exit-code ladder of every main.
skyshield_add_test(util_test
  SOURCES event_loop_test.cc process_supervisor_test.cc run_main_test.cc signal_stop_test.cc
  DEPS skyshield::util)
