// The motor board's byte protocol: framing and checksums (against a published NMEA sentence), the
// writers' formats, every parser rejection, and a property test: random noise around valid lines
// never crashes the reader, never delivers a line that was not sent, and never loses one that the
// noise did not touch.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "mvp/runtime/mcu_protocol.hpp"
#include "mvp/runtime/sensor_protocols.hpp"
#include "support/alloc_counter.hpp"

namespace mvp::mcu {
namespace {

std::string str(const char* p, std::size_t n) { return std::string(p, n); }

TEST(McuProtocol, ChecksumIsTheXorOfTheBodyAsInNmea) {
  // A published NMEA 0183 sentence: $GPGLL,5300.97914,N,00259.98174,E,125926,A*28
  const char body[] = "GPGLL,5300.97914,N,00259.98174,E,125926,A";
  EXPECT_EQ(checksum(body, std::strlen(body)), 0x28);
  char out[96];
  const std::size_t n = frame(body, std::strlen(body), out, sizeof(out));
  EXPECT_EQ(str(out, n), std::string("$") + body + "*28\r\n");
}

TEST(McuProtocol, WritersFormatAsTheBoardExpects) {
  char out[96];
  std::size_t n = write_pwmc(3, -0.25, out, sizeof(out));
  const std::string pwmc = str(out, n);
  EXPECT_EQ(pwmc.substr(0, 14), "$PWMC,3,-0.250");
  EXPECT_EQ(pwmc.substr(pwmc.size() - 2), "\r\n");
  n = write_pwmc(0, 2.0, out, sizeof(out));  // clamped to the thruster range
  EXPECT_EQ(str(out, n).substr(0, 13), "$PWMC,0,1.000");
  n = write_pwmc(0, std::nan(""), out, sizeof(out));  // never NaN on the wire
  EXPECT_EQ(str(out, n).substr(0, 13), "$PWMC,0,0.000");
  EXPECT_EQ(write_pwmc(16, 0.0, out, sizeof(out)), 0u);  // no channel 16
  n = write_pwmi(15, ChannelMode::pure, out, sizeof(out));
  EXPECT_EQ(str(out, n).substr(0, 10), "$PWMI,15,1");
  n = write_barr(1013.25, 10.0, 0.5, out, sizeof(out));
  EXPECT_EQ(str(out, n).rfind("$BARR,1013.25000,10.00000,0.50000*", 0), 0u) << str(out, n);
  n = write_mulr(15.9, 3.456, 54.9, out, sizeof(out));
  EXPECT_EQ(str(out, n).rfind("$MULR,15.90000,3.46,54.9*", 0), 0u) << str(out, n);
  EXPECT_EQ(write_pwmc(0, 0.0, out, 10), 0u);  // no room: nothing written
}

TEST(McuProtocol, EveryWriterRoundTripsThroughTheParser) {
  char out[96];
  Message m;
  auto parse = [&](std::size_t n) { return parse_line(out, n - 2, m); };  // without CR LF
  ASSERT_EQ(parse(write_pwmc(7, 0.123, out, sizeof(out))), LineError::ok);
  EXPECT_EQ(m.type, MessageType::pwmc);
  EXPECT_EQ(m.channel, 7);
  EXPECT_DOUBLE_EQ(m.value[0], 0.123);
  ASSERT_EQ(parse(write_pwmi(2, ChannelMode::pure, out, sizeof(out))), LineError::ok);
  EXPECT_EQ(m.mode, ChannelMode::pure);
  ASSERT_EQ(parse(write_pwmr(4, 12.5, ChannelMode::thruster, true, out, sizeof(out))), LineError::ok);
  EXPECT_EQ(m.channel, 4);
  EXPECT_DOUBLE_EQ(m.value[0], 12.5);
  EXPECT_TRUE(m.enabled);
  ASSERT_EQ(parse(write_barr(1100.5, 12.25, 0.85, out, sizeof(out))), LineError::ok);
  EXPECT_DOUBLE_EQ(m.value[0], 1100.5);
  EXPECT_DOUBLE_EQ(m.value[2], 0.85);
  ASSERT_EQ(parse(write_mulr(16.0, 2.5, 40.0, out, sizeof(out))), LineError::ok);
  EXPECT_EQ(m.type, MessageType::mulr);
  ASSERT_EQ(parse(write_safr(false, out, sizeof(out))), LineError::ok);
  EXPECT_FALSE(m.enabled);
  ASSERT_EQ(parse(write_ack(false, "PWMC", out, sizeof(out))), LineError::ok);
  EXPECT_EQ(m.type, MessageType::nack);
  EXPECT_STREQ(m.text, "PWMC");
}

TEST(McuProtocol, PulseWidthsFollowTheModes) {
  EXPECT_DOUBLE_EQ(pulse_us(-1.0, ChannelMode::thruster), 1100.0);
  EXPECT_DOUBLE_EQ(pulse_us(0.0, ChannelMode::thruster), 1500.0);
  EXPECT_DOUBLE_EQ(pulse_us(1.0, ChannelMode::thruster), 1900.0);
  EXPECT_DOUBLE_EQ(pulse_us(0.5, ChannelMode::thruster), 1700.0);
  EXPECT_DOUBLE_EQ(pulse_us(0.0, ChannelMode::pure), 1100.0);
  EXPECT_DOUBLE_EQ(pulse_us(1.0, ChannelMode::pure), 1900.0);
  EXPECT_DOUBLE_EQ(pulse_us(-3.0, ChannelMode::pure), 1100.0);
}

/// Frames a body with a correct checksum (to test what the checksum cannot catch).
std::string framed(const std::string& body) {
  char out[512];
  const std::size_t n = frame(body.data(), body.size(), out, sizeof(out));
  if (n > 0) return str(out, n - 2);
  char hex[3];
  std::snprintf(hex, sizeof(hex), "%02X", checksum(body.data(), body.size()));
  return "$" + body + "*" + hex;
}

TEST(McuProtocol, TheParserRejectsWhatIsWrongAndSaysWhy) {
  Message m;
  auto why = [&](const std::string& line) { return parse_line(line.data(), line.size(), m); };
  EXPECT_EQ(why("$PWMC,1,0.500*00"), LineError::bad_checksum);
  EXPECT_EQ(why("$PWMC,1,0.500"), LineError::no_checksum);
  EXPECT_EQ(why("$PWMC,1,0.500*4"), LineError::bad_checksum);
  EXPECT_EQ(why("$PWMC,1,0.500*4G"), LineError::bad_checksum);
  // '*' is the delimiter: one inside the body fails even when XX is the XOR of all before it (the
  // board's lines and the sensors' sentences share this framing check).
  EXPECT_EQ(why(framed("PWMC,1*,0.500")), LineError::bad_checksum);
  const std::string two_stars = framed("GPGGA,1*2");
  sensor_io::NmeaSentence nmea;
  EXPECT_EQ(sensor_io::parse_nmea(two_stars.data(), two_stars.size(), nmea), sensor_io::ParseError::bad_checksum);
  EXPECT_EQ(why(framed("XXXX,1")), LineError::unknown);
  EXPECT_EQ(why(framed("PWMC,1")), LineError::malformed);             // a field short
  EXPECT_EQ(why(framed("PWMC,16,0.5")), LineError::malformed);        // no channel 16
  EXPECT_EQ(why(framed("PWMC,-1,0.5")), LineError::malformed);
  EXPECT_EQ(why(framed("PWMC,1,1.5")), LineError::malformed);         // beyond the signal range
  EXPECT_EQ(why(framed("PWMC,1,nan")), LineError::malformed);
  EXPECT_EQ(why(framed("PWMC,1,inf")), LineError::malformed);
  EXPECT_EQ(why(framed("BARR,1e308,1,1")), LineError::malformed);     // no exponents, no 1e308
  EXPECT_EQ(why(framed("BARR,100000000.0,1,1")), LineError::malformed);  // beyond 1e7
  EXPECT_EQ(why(framed("BARR,1013.2,10,0.1,7")), LineError::malformed);  // a field too many
  EXPECT_EQ(why(framed("PWMR,1,2.0,2,1")), LineError::malformed);     // mode 2
  EXPECT_EQ(why(framed("SAFR,x")), LineError::malformed);
  EXPECT_EQ(why(framed("PWMC,1,0.5\x01")), LineError::malformed);     // not printable
  EXPECT_EQ(why(framed("PWMC,1, 0.5")), LineError::malformed);        // no spaces
  EXPECT_EQ(why(framed("ACK,TOOLONGTAG")), LineError::malformed);
  EXPECT_EQ(why(framed("A,B,C,D,E,F,G")), LineError::malformed);      // too many fields
  EXPECT_EQ(why("$" + std::string(200, 'A') + "*00"), LineError::oversize);
}

TEST(McuProtocol, TheReaderCountsEachKindOfDamage) {
  LineReader reader;
  std::vector<Message> got;
  auto feed = [&](const std::string& s) {
    reader.feed(s.data(), s.size(), [&](const Message& m) { got.push_back(m); }, [](LineError) {});
  };
  char out[96];
  const std::string good = str(out, write_pwmr(1, 3.0, ChannelMode::thruster, true, out, sizeof(out)));
  feed(good);
  feed("$BARR,1013.2");  // cut short by the next '$'
  feed(good);
  feed("$PWMR,1,3.000,0,1*00\r\n");  // wrong checksum
  feed("$" + std::string(300, 'Z') + "\r\n");  // oversize
  feed(std::string("\x00\xff\x13garbage", 11));  // noise between lines
  feed(good.substr(0, 5));  // a line split across reads ...
  feed(good.substr(5));     // ... still arrives
  EXPECT_EQ(got.size(), 3u);
  const LineCounts& c = reader.counts();
  EXPECT_EQ(c.lines, 3);
  EXPECT_EQ(c.truncated, 1);
  EXPECT_EQ(c.bad_checksum, 1);
  EXPECT_EQ(c.oversize, 1);
  EXPECT_EQ(c.noise_bytes, 11);
  EXPECT_EQ(c.rejected(), 3);
}

TEST(McuProtocol, RandomNoiseNeverForgesOrLosesUntouchedLines) {
  // 200 seeds: valid lines with random bytes between them (no '$', so the noise cannot cut a
  // line) must all arrive; the same lines with arbitrary bytes (any value) must never crash the
  // reader and never deliver more lines than were sent intact plus what noise could forge (a
  // forged line needs a correct checksum: rare but possible, so the bound is "at most the sent").
  std::size_t total_lines = 0;
  for (unsigned seed = 0; seed < 200; ++seed) {
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> byte(0, 255), count(0, 40), ch(0, 15);
    std::uniform_real_distribution<double> sig(-1.0, 1.0);
    std::string stream, hostile;
    std::vector<std::pair<int, double>> sent;
    char out[96];
    for (int i = 0; i < 50; ++i) {
      const int c = ch(rng);
      const double s = std::round(sig(rng) * 1000.0) / 1000.0;
      sent.emplace_back(c, s);
      const std::string line = str(out, write_pwmc(c, s, out, sizeof(out)));
      stream += line;
      hostile += line;
      for (int k = count(rng); k > 0; --k) {
        char b = static_cast<char>(byte(rng));
        hostile += b;
        if (b == '$' || b == '\r' || b == '\n') b = '#';
        stream += b;
      }
    }
    LineReader reader;
    std::vector<std::pair<int, double>> got;
    got.reserve(64);
    mvp::test::AllocationCounter allocations;
    reader.feed(stream.data(), stream.size(), [&](const Message& m) { got.emplace_back(m.channel, m.value[0]); },
                [](LineError) {});
    const long allocated = allocations.count();
    ASSERT_EQ(allocated, 0) << "seed " << seed;
    ASSERT_EQ(got.size(), sent.size()) << "seed " << seed;
    for (std::size_t i = 0; i < sent.size(); ++i) {
      EXPECT_EQ(got[i].first, sent[i].first);
      EXPECT_DOUBLE_EQ(got[i].second, sent[i].second);
    }
    LineReader hostile_reader;
    long delivered = 0;
    hostile_reader.feed(hostile.data(), hostile.size(), [&](const Message& m) {
      ++delivered;
      EXPECT_TRUE(m.channel >= 0 && m.channel < kMaxChannels);
    }, [](LineError) {});
    EXPECT_LE(delivered, 50);
    EXPECT_EQ(hostile_reader.counts().bytes, static_cast<long>(hostile.size()));
    total_lines += got.size();
  }
  EXPECT_EQ(total_lines, 200u * 50u);
}

}  // namespace
}  // namespace mvp::mcu
