// The two CRCs of the protocol against published check values (the CRC catalogue's check of
// "123456789", the iSCSI vectors of RFC 3720 B.4), and incremental == one-shot.
#include <QTest>
#include <array>
#include <cstdint>
#include <span>
#include <string_view>

#include "hardware/protocol/crc.h"

using namespace smc::protocol;

namespace {

std::span<const std::uint8_t> bytes(std::string_view s) {
  return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

}  // namespace

class TestProtocolCrc : public QObject {
  Q_OBJECT
 private slots:
  void crc8CheckValue() {
    // CRC-8/I-432-1 (ITU-T I.432.1, the ATM HEC): check = 0xA1.
    QCOMPARE(crc8_header(bytes("123456789")), std::uint8_t{0xA1});
    // The xorout 0x55 makes an all-zero header check non-zero.
    QCOMPARE(crc8_header({}), std::uint8_t{0x55});
    const std::array<std::uint8_t, 3> zeros{};
    QCOMPARE(crc8_header(zeros), std::uint8_t{0x55});
    const std::array<std::uint8_t, 3> ones{0xFF, 0xFF, 0xFF};
    QCOMPARE(crc8_header(ones), std::uint8_t{0x5A});
  }

  void crc8DetectsEverySingleBitError() {
    const std::array<std::uint8_t, 3> header{0x41, 0x20, 0x00};
    const std::uint8_t good = crc8_header(header);
    for (int bit = 0; bit < 24; ++bit) {
      auto h = header;
      h[static_cast<std::size_t>(bit / 8)] ^= static_cast<std::uint8_t>(1u << (bit % 8));
      QVERIFY2(crc8_header(h) != good, qPrintable(QString("bit %1").arg(bit)));
    }
  }

  void crc32cCheckValue() {
    QCOMPARE(crc32c(bytes("123456789")), std::uint32_t{0xE3069283});
    QCOMPARE(crc32c({}), std::uint32_t{0x00000000});
  }

  void crc32cRfc3720Vectors() {
    std::array<std::uint8_t, 32> b{};
    QCOMPARE(crc32c(b), std::uint32_t{0x8A9136AA});  // 32 bytes of 0x00
    b.fill(0xFF);
    QCOMPARE(crc32c(b), std::uint32_t{0x62A8AB43});  // 32 bytes of 0xFF
    for (std::size_t i = 0; i < 32; ++i) b[i] = static_cast<std::uint8_t>(i);
    QCOMPARE(crc32c(b), std::uint32_t{0x46DD794E});  // 0x00, 0x01, ..., 0x1F
    for (std::size_t i = 0; i < 32; ++i) b[i] = static_cast<std::uint8_t>(31 - i);
    QCOMPARE(crc32c(b), std::uint32_t{0x113FDB5C});  // 0x1F, 0x1E, ..., 0x00
  }

  void crc32cIncrementalEqualsOneShot() {
    const auto all = bytes("The quick brown fox jumps over the lazy dog, 0123456789");
    const std::uint32_t whole = crc32c(all);
    for (std::size_t cut = 0; cut <= all.size(); ++cut) {
      std::uint32_t s = crc32c_begin();
      s = crc32c_update(s, all.first(cut));
      s = crc32c_update(s, all.subspan(cut));
      QCOMPARE(crc32c_end(s), whole);
    }
  }
};

QTEST_APPLESS_MAIN(TestProtocolCrc)
#include "test_protocol_crc.moc"
