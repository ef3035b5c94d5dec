#include "loop/loop_messages.h"

namespace skyshield::loop {

const char* ToString(CommandSource source) {
  switch (source) {
    case CommandSource::kPolicy: return "policy";
    case CommandSource::kBackup: return "backup";
    case CommandSource::kFailsafe: return "failsafe";
    case CommandSource::kNone: return "none";
  }
  return "none";
}

const char* ToString(BoundsKind kind) {
  switch (kind) {
    case BoundsKind::kLearned: return "learned";
    case BoundsKind::kWorstCase: return "worst_case";
    case BoundsKind::kWarmup: return "warmup";
    case BoundsKind::kFixedBox: return "fixed_box";
  }
  return "worst_case";
}

}  // namespace skyshield::loop
