// crazyradio_link.h documents the contract and the sources relied on.

#include "radio/crazyradio_link.h"

#include <libusb.h>

#include <algorithm>
#include <cctype>
#include <stdexcept>
#include <utility>

#include "crtp/crtp_packet.h"

namespace skyshield::radio {
namespace {

constexpr const char* kNoRadio = "no Crazyradio (USB 1915:7777) found";
constexpr int kInterface = 0;
constexpr int kConfiguration = 1;
constexpr int kReplyBufferSize = 64;

std::string UsbErrorName(int result) { return libusb_error_name(result); }

/// A libusb context of its own (so that the link does not share libusb's default context with anyone).
class UsbContext {
 public:
  UsbContext() {
    const int result = libusb_init(&context_);
    if (result != LIBUSB_SUCCESS) {
      context_ = nullptr;
      error_ = result;
    }
  }
  ~UsbContext() {
    if (context_ != nullptr) libusb_exit(context_);
  }
  UsbContext(const UsbContext&) = delete;
  UsbContext& operator=(const UsbContext&) = delete;
  libusb_context* get() const { return context_; }
  int error() const { return error_; }
  libusb_context* release() {
    libusb_context* context = context_;
    context_ = nullptr;
    return context;
  }

 private:
  libusb_context* context_ = nullptr;
  int error_ = LIBUSB_SUCCESS;
};

/// The dongles present, referenced (the caller unrefs them), in enumeration order, with their descriptors.
struct FoundDevice {
  libusb_device* device = nullptr;
  libusb_device_descriptor descriptor{};
};

std::vector<FoundDevice> ListCrazyradios(libusb_context* context) {
  std::vector<FoundDevice> found;
  libusb_device** list = nullptr;
  const ssize_t count = libusb_get_device_list(context, &list);
  if (count < 0) return found;
  for (ssize_t i = 0; i < count; ++i) {
    libusb_device_descriptor descriptor{};
    if (libusb_get_device_descriptor(list[i], &descriptor) != LIBUSB_SUCCESS) continue;
    if (descriptor.idVendor != kCrazyradioVendorId || descriptor.idProduct != kCrazyradioProductId) continue;
    found.push_back({libusb_ref_device(list[i]), descriptor});
  }
  libusb_free_device_list(list, 1);
  return found;
}

void UnrefAll(std::vector<FoundDevice>* devices) {
  for (FoundDevice& device : *devices) libusb_unref_device(device.device);
  devices->clear();
}

std::string ReadSerial(libusb_device_handle* handle, const libusb_device_descriptor& descriptor) {
  if (descriptor.iSerialNumber == 0) return "";
  unsigned char text[128] = {};
  const int length = libusb_get_string_descriptor_ascii(handle, descriptor.iSerialNumber, text, sizeof(text));
  if (length <= 0) return "";
  std::string serial(reinterpret_cast<const char*>(text), static_cast<size_t>(length));
  for (char& c : serial) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return serial;
}

/// Configuration 1 and interface 0; the libusb result and the step that failed.
int Claim(libusb_device_handle* handle, const char** step) {
  int result = libusb_set_configuration(handle, kConfiguration);
  if (result != LIBUSB_SUCCESS) {
    *step = "set configuration 1";
    return result;
  }
  result = libusb_claim_interface(handle, kInterface);
  if (result != LIBUSB_SUCCESS) *step = "claim interface 0";
  return result;
}

int SendVendorRequest(libusb_device_handle* handle, const VendorRequest& request) {
  std::vector<uint8_t> data = request.data;
  const int result = libusb_control_transfer(handle, kVendorOutRequestType, static_cast<uint8_t>(request.request),
                                             request.value, request.index, data.empty() ? nullptr : data.data(),
                                             static_cast<uint16_t>(data.size()), kUsbTimeoutMs);
  return result < 0 ? result : LIBUSB_SUCCESS;
}

int Configure(libusb_device_handle* handle, const CrazyradioSettings& settings) {
  for (const VendorRequest& request : ConfigurationRequests(settings)) {
    const int result = SendVendorRequest(handle, request);
    if (result != LIBUSB_SUCCESS) return result;
  }
  return LIBUSB_SUCCESS;
}

int BulkTransfer(libusb_device_handle* handle, const Packet& out, std::vector<uint8_t>* reply) {
  Packet buffer = out;
  int written = 0;
  int result = libusb_bulk_transfer(handle, kCrazyradioOutEndpoint, buffer.data(), static_cast<int>(buffer.size()),
                                    &written, kUsbTimeoutMs);
  if (result != LIBUSB_SUCCESS) return result;
  uint8_t in[kReplyBufferSize];
  int read = 0;
  result = libusb_bulk_transfer(handle, kCrazyradioInEndpoint, in, sizeof(in), &read, kUsbTimeoutMs);
  if (result != LIBUSB_SUCCESS) return result;
  reply->assign(in, in + read);
  return LIBUSB_SUCCESS;
}

}  // namespace

bool IsFatalUsbError(int libusb_result) {
  switch (libusb_result) {
    case LIBUSB_SUCCESS:
    case LIBUSB_ERROR_TIMEOUT:
    case LIBUSB_ERROR_INTERRUPTED:
      return false;
    default:
      return libusb_result < 0;
  }
}

std::string UsbOpenProblem(const char* step, int libusb_result) {
  const std::string what = std::string(step) + " failed with " + UsbErrorName(libusb_result);
  if (libusb_result == LIBUSB_ERROR_BUSY) {
    return "Crazyradio is busy (" + what + "): another program (cfclient, a second gateway) has claimed it";
  }
  if (libusb_result == LIBUSB_ERROR_ACCESS) {
    return "no permission to use the Crazyradio (" + what + "): install the udev rule " +
           std::string(kCrazyradioUdevRule) + " in /etc/udev/rules.d/99-crazyradio.rules, add the user to group " +
           "plugdev and re-plug the dongle; or another program has claimed it";
  }
  if (libusb_result == LIBUSB_ERROR_NO_DEVICE) return std::string(kNoRadio) + " (" + what + ": unplugged)";
  return "cannot open the Crazyradio (" + what + ")";
}

// ---- CrazyradioLink ----

namespace {

/// The opened dongle: closes what was opened, whatever the step that failed.
struct Usb : CrazyradioTransport {
  libusb_context* context = nullptr;
  libusb_device_handle* handle = nullptr;
  bool claimed = false;

  ~Usb() override {
    if (handle != nullptr) {
      if (claimed) libusb_release_interface(handle, kInterface);
      libusb_close(handle);
    }
    if (context != nullptr) libusb_exit(context);
  }
  int Transfer(const Packet& out, std::vector<uint8_t>* reply) override {
    reply->clear();
    return BulkTransfer(handle, out, reply);
  }
};

std::unique_ptr<CrazyradioTransport> CheckedTransport(std::unique_ptr<CrazyradioTransport> transport) {
  if (!transport) throw std::invalid_argument("CrazyradioLink: the transport is null");
  return transport;
}

}  // namespace

CrazyradioLink::CrazyradioLink(std::unique_ptr<CrazyradioTransport> transport, const RadioUri& uri,
                               size_t queue_capacity)
    : uri_(FormatRadioUri(uri)),
      settings_(CrazyradioSettingsFor(uri)),
      transport_(CheckedTransport(std::move(transport))),
      outgoing_(queue_capacity),
      received_(queue_capacity) {
  worker_ = std::thread([this] { Run(); });
}

CrazyradioLink::CrazyradioLink(const RadioUri& uri, size_t queue_capacity)
    : uri_(FormatRadioUri(uri)), settings_(CrazyradioSettingsFor(uri)), outgoing_(queue_capacity), received_(queue_capacity) {
  auto owned = std::make_unique<Usb>();
  Usb* usb = owned.get();
  transport_ = std::move(owned);
  UsbContext context;
  if (context.get() == nullptr) throw LinkError(uri_, std::string(kNoRadio) + " (libusb: " + UsbErrorName(context.error()) + ")");
  std::vector<FoundDevice> devices = ListCrazyradios(context.get());
  if (devices.empty()) throw LinkError(uri_, kNoRadio);

  // Pick the device: by index, or by opening each until the serial matches.
  std::string problem;
  if (uri.device_index) {
    if (*uri.device_index >= static_cast<int>(devices.size())) {
      const size_t present = devices.size();
      UnrefAll(&devices);
      throw LinkError(uri_, std::string(kNoRadio) + " with index " + std::to_string(*uri.device_index) + " (" +
                                std::to_string(present) + " present)");
    }
    const FoundDevice& chosen = devices[static_cast<size_t>(*uri.device_index)];
    const int result = libusb_open(chosen.device, &usb->handle);
    if (result != LIBUSB_SUCCESS) {
      usb->handle = nullptr;
      problem = UsbOpenProblem("open", result);
    } else {
      bcd_device_ = chosen.descriptor.bcdDevice;
    }
  } else {
    problem = std::string(kNoRadio) + " with serial " + uri.device_serial;
    for (const FoundDevice& candidate : devices) {
      libusb_device_handle* handle = nullptr;
      const int result = libusb_open(candidate.device, &handle);
      if (result != LIBUSB_SUCCESS) {
        problem += "; one dongle could not be read: " + UsbOpenProblem("open", result);
        continue;
      }
      if (ReadSerial(handle, candidate.descriptor) == uri.device_serial) {
        usb->handle = handle;
        bcd_device_ = candidate.descriptor.bcdDevice;
        problem.clear();
        break;
      }
      libusb_close(handle);
    }
  }
  UnrefAll(&devices);
  usb->context = context.release();  // from here on ~Usb closes what was opened
  if (usb->handle == nullptr) throw LinkError(uri_, problem);

  const char* step = "";
  int result = Claim(usb->handle, &step);
  if (result != LIBUSB_SUCCESS) throw LinkError(uri_, UsbOpenProblem(step, result));
  usb->claimed = true;
  if (CrazyradioFirmwareVersion(bcd_device_) < kMinimumCrazyradioFirmware) {
    throw LinkError(uri_, "Crazyradio firmware " + FormatCrazyradioFirmwareVersion(bcd_device_) +
                              " is too old: 0.4 or newer needed");
  }
  result = Configure(usb->handle, settings_);
  if (result != LIBUSB_SUCCESS) throw LinkError(uri_, "cannot configure the Crazyradio: " + UsbErrorName(result));
  worker_ = std::thread([this] { Run(); });
}

CrazyradioLink::~CrazyradioLink() { Close(); }

void CrazyradioLink::Close() {
  std::lock_guard<std::mutex> lock(close_mutex_);
  stop_ = true;
  connected_ = false;
  outgoing_.Close();
  received_.Close();
  if (worker_.joinable()) worker_.join();
  transport_.reset();
}

bool CrazyradioLink::Send(const Packet& packet) {
  if (!connected_.load() || !IsWellFormedPacket(packet)) return false;
  if (!outgoing_.Push(packet)) {
    std::lock_guard<std::mutex> lock(statistics_mutex_);
    ++statistics_.send_failures;
    return false;
  }
  return true;
}

std::optional<Packet> CrazyradioLink::Receive(std::chrono::milliseconds timeout) {
  std::optional<Packet> packet = received_.Pop(timeout);
  if (packet) {
    std::lock_guard<std::mutex> lock(statistics_mutex_);
    ++statistics_.packets_received;
  }
  return packet;
}

LinkStatistics CrazyradioLink::statistics() const {
  std::lock_guard<std::mutex> lock(statistics_mutex_);
  LinkStatistics statistics = statistics_;
  statistics.link_quality = quality_.quality();
  return statistics;
}

void CrazyradioLink::Fail() {
  connected_ = false;
  outgoing_.Close();
  received_.Close();
}

void CrazyradioLink::Run() {
  std::vector<uint8_t> reply;
  int timeouts_in_a_row = 0;
  // Returns false when the dongle is gone; `outcome` is the classified reply otherwise.
  auto transmit = [&](const Packet& out, TransmitOutcome* outcome) {
    reply.clear();
    const int result = transport_->Transfer(out, &reply);
    if (IsFatalUsbError(result)) return false;
    if (result == LIBUSB_ERROR_TIMEOUT || result == LIBUSB_ERROR_INTERRUPTED) {
      if (++timeouts_in_a_row > kMaxUsbTimeoutsInARow) return false;
      *outcome = TransmitOutcome{};
      outcome->retries = settings_.arc;
      return true;
    }
    timeouts_in_a_row = 0;
    *outcome = ClassifyReply(crtp::ByteSpan{reply.data(), reply.size()}, settings_.arc);
    return true;
  };

  SafelinkState safelink;
  if (settings_.try_safelink) {
    const Packet handshake(kSafelinkHandshake.begin(), kSafelinkHandshake.end());
    for (int attempt = 0; attempt < kSafelinkHandshakeAttempts && !stop_.load(); ++attempt) {
      TransmitOutcome outcome;
      if (!transmit(handshake, &outcome)) return Fail();
      if (outcome.acknowledged() && outcome.packet == handshake) {
        safelink_active_ = true;
        break;
      }
    }
  }

  const Packet null_packet = crtp::EncodeNullPacket();
  Packet current = null_packet;
  bool current_is_null = true;
  int attempts = 0;
  PollBackoff backoff;
  while (!stop_.load()) {
    Packet out = current;
    if (safelink_active_) out[0] = safelink.Stamp(out[0]);
    TransmitOutcome outcome;
    if (!transmit(out, &outcome)) return Fail();
    if (safelink_active_) safelink.OnReply(outcome);
    ++attempts;
    {
      std::lock_guard<std::mutex> lock(statistics_mutex_);
      statistics_.retries += outcome.retries;
      if (current_is_null) ++statistics_.null_polls;
      if (outcome.kind == TransmitOutcome::Kind::kMalformed) ++statistics_.malformed;
      quality_.Record(outcome.acknowledged() && outcome.retries == 0);
      if (outcome.acknowledged() && !current_is_null) ++statistics_.packets_sent;
      if (!outcome.acknowledged() && !current_is_null && attempts >= kMaxAttemptsPerPacket) ++statistics_.send_failures;
    }

    int wait_ms = 0;
    if (outcome.acknowledged()) {
      if (outcome.kind == TransmitOutcome::Kind::kPacketAck && !received_.Push(outcome.packet)) {
        std::lock_guard<std::mutex> lock(statistics_mutex_);
        ++statistics_.dropped_received;
      }
      wait_ms = backoff.OnAck(!outcome.packet.empty());
    } else if (!current_is_null && attempts < kMaxAttemptsPerPacket) {
      continue;  // resend the same host packet
    }

    // Next: a host packet if one is queued (waiting up to the back-off), else a null packet to poll.
    std::optional<Packet> next = outgoing_.Pop(std::chrono::milliseconds(wait_ms));
    current_is_null = !next.has_value();
    current = next ? std::move(*next) : null_packet;
    attempts = 0;
  }
}

// ---- Scan ----

std::vector<RadioScan> ScanForCopters(const ScanOptions& options) {
  if (options.first_channel < 0 || options.last_channel > kMaxRadioChannel || options.first_channel > options.last_channel) {
    throw std::invalid_argument("ScanForCopters: channels must satisfy 0 <= first <= last <= 125, got " +
                                std::to_string(options.first_channel) + ".." + std::to_string(options.last_channel));
  }
  if (options.rates.empty()) throw std::invalid_argument("ScanForCopters: no data rate to scan");
  std::vector<RadioScan> scans;
  UsbContext context;
  if (context.get() == nullptr) return scans;
  std::vector<FoundDevice> devices = ListCrazyradios(context.get());
  for (size_t i = 0; i < devices.size(); ++i) {
    RadioScan scan;
    scan.index = static_cast<int>(i);
    scan.bcd_device = devices[i].descriptor.bcdDevice;
    libusb_device_handle* handle = nullptr;
    int result = libusb_open(devices[i].device, &handle);
    if (result != LIBUSB_SUCCESS) {
      scan.error = UsbOpenProblem("open", result);
      scans.push_back(std::move(scan));
      continue;
    }
    scan.serial = ReadSerial(handle, devices[i].descriptor);
    const char* step = "";
    result = Claim(handle, &step);
    if (result != LIBUSB_SUCCESS) {
      scan.error = UsbOpenProblem(step, result);
    } else {
      CrazyradioSettings settings;
      settings.address = options.address;
      settings.arc = 1;  // cflib scan_interface: set_arc(1)
      settings.rate = options.rates.front();
      settings.channel = options.first_channel;
      result = Configure(handle, settings);
      for (const DataRate rate : options.rates) {
        if (result != LIBUSB_SUCCESS) break;
        result = SendVendorRequest(handle, {CrazyradioRequest::kSetDataRate, static_cast<uint16_t>(rate), 0, {}});
        for (int channel = options.first_channel; channel <= options.last_channel && result == LIBUSB_SUCCESS; ++channel) {
          result = SendVendorRequest(handle, {CrazyradioRequest::kSetRadioChannel, static_cast<uint16_t>(channel), 0, {}});
          if (result != LIBUSB_SUCCESS) break;
          std::vector<uint8_t> reply;
          result = BulkTransfer(handle, crtp::EncodeNullPacket(), &reply);
          if (result == LIBUSB_ERROR_TIMEOUT) result = LIBUSB_SUCCESS;  // no answer on this channel
          if (result == LIBUSB_SUCCESS && !reply.empty() &&
              ClassifyReply(crtp::ByteSpan{reply.data(), reply.size()}, settings.arc).acknowledged()) {
            scan.copters.push_back({channel, rate});
          }
        }
      }
      if (result != LIBUSB_SUCCESS) scan.error = "scan stopped: " + UsbErrorName(result);
      libusb_release_interface(handle, kInterface);
    }
    libusb_close(handle);
    scans.push_back(std::move(scan));
  }
  UnrefAll(&devices);
  return scans;
}

}  // namespace skyshield::radio
