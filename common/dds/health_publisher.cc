#include "dds/health_publisher.h"

#include "dds/codec.h"
#include "security/access_table.h"

namespace skyshield::dds {

HealthPublisher::HealthPublisher(Participant& participant, std::string service, std::string drone_id)
    : service_(std::move(service)),
      drone_id_(std::move(drone_id)),
      writer_(participant, kHealthTopic, "", &participant.PublisherIn(security::HealthPartition(service_))) {}

void HealthPublisher::Publish(loop::HealthReport report) {
  report.service = service_;
  report.drone_id = drone_id_;
  report.seq = seq_++;
  if (!ready_) report.status = loop::HealthStatus::kStarting;
  writer_.Write(Encode(report));
}

msg::Health Encode(const loop::HealthReport& r) {
  msg::Health m;
  m.service(BoundedKey(r.service, kServiceBound, "service"));
  m.drone_id(BoundedKey(r.drone_id, kDroneIdBound, "drone_id"));
  m.seq(r.seq);
  m.stamp_ns(NowNs());
  switch (r.status) {
    case loop::HealthStatus::kStarting: m.status(msg::HEALTH_STARTING); break;
    case loop::HealthStatus::kOk: m.status(msg::HEALTH_OK); break;
    case loop::HealthStatus::kDegraded: m.status(msg::HEALTH_DEGRADED); break;
    case loop::HealthStatus::kStopping: m.status(msg::HEALTH_STOPPING); break;
  }
  m.processed(r.processed);
  m.rejected_samples(r.rejected_samples);
  m.timeouts(r.timeouts);
  m.failsafes(r.failsafes);
  m.latency_us_p50(r.latency_us_p50);
  m.latency_us_p99(r.latency_us_p99);
  m.detail(BoundedText(r.detail, kDetailBound));
  return m;
}

loop::HealthReport Decode(const msg::Health& m) {
  loop::HealthReport r;
  r.service = m.service();
  r.drone_id = m.drone_id();
  r.seq = m.seq();
  switch (m.status()) {
    case msg::HEALTH_STARTING: r.status = loop::HealthStatus::kStarting; break;
    case msg::HEALTH_OK: r.status = loop::HealthStatus::kOk; break;
    case msg::HEALTH_STOPPING: r.status = loop::HealthStatus::kStopping; break;
    default: r.status = loop::HealthStatus::kDegraded; break;
  }
  r.processed = m.processed();
  r.rejected_samples = m.rejected_samples();
  r.timeouts = m.timeouts();
  r.failsafes = m.failsafes();
  r.latency_us_p50 = m.latency_us_p50();
  r.latency_us_p99 = m.latency_us_p99();
  r.detail = m.detail();
  return r;
}

}  // namespace skyshield::dds
