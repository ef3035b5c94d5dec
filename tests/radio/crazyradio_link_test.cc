// Without a Crazyradio (none is attached where these tests run): opening fails with the LinkError naming the URI,
// the USB error classification, and the scan's argument checks. A test that finds a dongle attached skips.

#include "radio/crazyradio_link.h"

#include <libusb.h>

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace skyshield::radio {
namespace {

bool RadioAttached() { return !ScanForCopters(ScanOptions{kDefaultRadioAddress, {DataRate::k2M}, 0, 0}).empty(); }

TEST(CrazyradioLink, NoDongleIsALinkErrorNamingTheUri) {
  if (RadioAttached()) GTEST_SKIP() << "a Crazyradio is attached";
  for (const std::string uri : {"radio://0/80/2M/E7E7E7E7E7", "radio://3/80/2M", "radio://ABCDEF0123/80/1M"}) {
    try {
      OpenLink(uri);
      ADD_FAILURE() << "opened " << uri;
    } catch (const LinkError& error) {
      EXPECT_EQ(error.uri(), FormatRadioUri(ParseRadioUri(uri)));
      const std::string text = error.what();
      EXPECT_EQ(text.rfind(error.uri() + ": no Crazyradio (USB 1915:7777) found", 0), 0u) << text;
    }
  }
}

TEST(CrazyradioLink, ScanWithoutDongleIsEmpty) {
  if (RadioAttached()) GTEST_SKIP() << "a Crazyradio is attached";
  EXPECT_TRUE(ScanForCopters().empty());
}

TEST(CrazyradioLink, ScanPreconditions) {
  EXPECT_THROW(ScanForCopters(ScanOptions{kDefaultRadioAddress, {DataRate::k2M}, -1, 10}), std::invalid_argument);
  EXPECT_THROW(ScanForCopters(ScanOptions{kDefaultRadioAddress, {DataRate::k2M}, 0, 126}), std::invalid_argument);
  EXPECT_THROW(ScanForCopters(ScanOptions{kDefaultRadioAddress, {DataRate::k2M}, 10, 9}), std::invalid_argument);
  EXPECT_THROW(ScanForCopters(ScanOptions{kDefaultRadioAddress, {}, 0, 125}), std::invalid_argument);
}

TEST(CrazyradioLink, FatalUsbErrors) {
  EXPECT_TRUE(IsFatalUsbError(LIBUSB_ERROR_NO_DEVICE));
  EXPECT_TRUE(IsFatalUsbError(LIBUSB_ERROR_IO));
  EXPECT_TRUE(IsFatalUsbError(LIBUSB_ERROR_PIPE));
  EXPECT_TRUE(IsFatalUsbError(LIBUSB_ERROR_OVERFLOW));
  EXPECT_FALSE(IsFatalUsbError(LIBUSB_SUCCESS));
  EXPECT_FALSE(IsFatalUsbError(LIBUSB_ERROR_TIMEOUT));
  EXPECT_FALSE(IsFatalUsbError(LIBUSB_ERROR_INTERRUPTED));
}

TEST(CrazyradioLink, OpenProblemsSayBusyOrPermission) {
  const std::string busy = UsbOpenProblem("claim interface 0", LIBUSB_ERROR_BUSY);
  EXPECT_EQ(busy,
            "Crazyradio is busy (claim interface 0 failed with LIBUSB_ERROR_BUSY): another program (cfclient, a "
            "second gateway) has claimed it");
  const std::string access = UsbOpenProblem("open", LIBUSB_ERROR_ACCESS);
  EXPECT_EQ(access.rfind("no permission to use the Crazyradio (open failed with LIBUSB_ERROR_ACCESS): install the "
                         "udev rule SUBSYSTEM==\"usb\", ATTRS{idVendor}==\"1915\", ATTRS{idProduct}==\"7777\"",
                         0),
            0u)
      << access;
  EXPECT_EQ(UsbOpenProblem("open", LIBUSB_ERROR_NO_DEVICE),
            "no Crazyradio (USB 1915:7777) found (open failed with LIBUSB_ERROR_NO_DEVICE: unplugged)");
  EXPECT_EQ(UsbOpenProblem("open", LIBUSB_ERROR_IO), "cannot open the Crazyradio (open failed with LIBUSB_ERROR_IO)");
}

}  // namespace
}  // namespace skyshield::radio
