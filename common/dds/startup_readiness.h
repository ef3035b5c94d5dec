#pragma once

#include <chrono>
#include <functional>

#include "dds/health_publisher.h"
#include "util/event_loop.h"

namespace skyshield::dds {

/// Checks every 20 ms whether a service's endpoints have matched their peers (`ready`); the first time they
/// have, marks the health publisher ready and publishes a report at once (`publish`), so that a lockstep
/// gateway waiting for every service can start without losing the first samples to discovery. The check stops
/// then: a flying service is not woken by it.
inline void AnnounceReadiness(util::EventLoop& loop, HealthPublisher& health, std::function<bool()> ready,
                              std::function<void()> publish) {
  loop.EveryUntilDone(std::chrono::milliseconds(20), [&health, ready = std::move(ready), publish = std::move(publish)] {
    if (health.ready()) return true;
    if (!ready()) return false;
    health.MarkReady();
    publish();
    return true;
  });
}

}  // namespace skyshield::dds
