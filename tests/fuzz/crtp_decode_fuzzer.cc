// libFuzzer target: bytes as the Crazyradio hands them over → every decoder of common/crtp. The whole input
// goes through each packet decoder (most refuse it at the header), through the radio reply decoder, and the
// log data values through log value unpacking with a fixed mixed layout. No decoder may crash, throw or read
// past the input; a refusal is a DecodeError.

#include <cstddef>
#include <cstdint>

#include "crtp/commander_packets.h"
#include "crtp/crazyradio_reply.h"
#include "crtp/link_packets.h"
#include "crtp/localization_packets.h"
#include "crtp/log_packets.h"
#include "crtp/log_value_decoder.h"
#include "crtp/param_packets.h"

namespace {

using namespace skyshield::crtp;

constexpr ParamValueType kParamTypes[] = {ParamValueType::kInt8,   ParamValueType::kInt16,  ParamValueType::kInt32,
                                          ParamValueType::kInt64,  ParamValueType::kFp16,   ParamValueType::kFloat,
                                          ParamValueType::kDouble, ParamValueType::kUint8,  ParamValueType::kUint16,
                                          ParamValueType::kUint32, ParamValueType::kUint64};

void DecodeEveryPacket(ByteSpan bytes) {
  (void)DecodeFrame(bytes);
  (void)IsNullPacket(bytes);
  (void)DecodeRpytSetpoint(bytes);
  (void)DecodeStopSetpoint(bytes);
  (void)DecodePositionSetpoint(bytes);
  (void)DecodeVelocityWorldSetpoint(bytes);
  (void)DecodeNotifySetpointsStop(bytes);
  (void)DecodeExternalPosition(bytes);
  (void)DecodeExternalPose(bytes);
  (void)DecodeEmergencyStop(bytes);
  (void)DecodeLogTocInfoRequest(bytes);
  (void)DecodeLogTocInfoReply(bytes);
  (void)DecodeLogTocItemRequest(bytes);
  (void)DecodeLogTocItemReply(bytes);
  (void)DecodeLogCreateBlock(bytes);
  (void)DecodeLogStartBlock(bytes);
  (void)DecodeLogBlockCommand(bytes, LogControlCommand::kStopBlock);
  (void)DecodeLogBlockCommand(bytes, LogControlCommand::kDeleteBlock);
  (void)DecodeLogReset(bytes);
  (void)DecodeLogControlReply(bytes);
  (void)DecodeParamTocInfoReply(bytes);
  (void)DecodeParamTocItemRequest(bytes);
  (void)DecodeParamTocItemReply(bytes);
  (void)DecodeParamReadRequest(bytes);
  for (ParamValueType type : kParamTypes) {
    (void)DecodeParamReadReply(bytes, type);
    (void)DecodeParamWrite(bytes, type);
    (void)DecodeParamWriteReply(bytes, type);
  }
  (void)DecodeLinkEcho(bytes);
  (void)DecodeLinkSourceReply(bytes);
  (void)DecodeProtocolVersionReply(bytes);
  (void)DecodeFirmwareVersionReply(bytes);

  const DecodeResult<LogData> data = DecodeLogData(bytes);
  if (data.ok()) {
    static const LogBlockLayout layout({LogVariableType::kFloat, LogVariableType::kFp16, LogVariableType::kInt16,
                                        LogVariableType::kUint8, LogVariableType::kUint32});
    (void)DecodeLogValues(layout, AsSpan(data.value().values));
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const ByteSpan bytes{data, size};
  DecodeEveryPacket(bytes);
  // The same bytes as a Crazyradio USB reply, and its ack payload as a packet.
  const DecodeResult<RadioReply> reply = DecodeRadioReply(bytes);
  if (reply.ok() && !reply.value().payload.empty()) DecodeEveryPacket(AsSpan(reply.value().payload));
  return 0;
}
