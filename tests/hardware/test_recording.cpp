// Recordings whose header text is hostile (issue 10, defect 11): `smc-target --firmware-id 'fw "q"'`
// made the file unreadable. What the recorder writes is escaped and the reader gives it back exactly:
// quotes, commas, line breaks, backslashes, control and non-ASCII characters, in the firmware id and
// in channel names and units. Older recordings (nothing escaped) still read.
#include <QDir>
#include <QFile>
#include <QProcess>
#include <QTemporaryDir>
#include <QTest>
#include <cmath>
#include <limits>

#include "hardware/telemetry_recorder.h"

using namespace smc::hardware;

class TestRecording : public QObject {
  Q_OBJECT
 private slots:
  void hostileTextRoundTrips() {
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("r.csv"));
    const QString id =
        QString::fromUtf8("fw \"q\", v1\nline2\\x\t\x01 \xc2\xb5s \xe2\x86\x92 \xf0\x9f\x9a\x80");
    const std::vector<RecordedChannel> channels = {
        {QStringLiteral("plain"), QStringLiteral("rad")},
        {QStringLiteral("a,b \"c\""), QStringLiteral("A")},
        {QString::fromUtf8("two\nlines \xce\xb8"), QString::fromUtf8("\xc2\xb0")},
        {QStringLiteral("x [y"), QStringLiteral("V,s")},
    };
    TelemetryRecorder rec;
    QVERIFY(rec.open(path, channels, 5000, id, 10));
    // A NaN with its sign bit set: to_chars writes "-nan", which no reader took back.
    const float values[] = {1.0f, -std::numeric_limits<float>::quiet_NaN(), 3.0f, 4.0f, 5.0f, 6.0f, 7.0f,
                            8.0f};
    const float scales[] = {1.0f, 1.0f, 1.0f, 1.0f};
    rec.append(10, 1, 4, 2, values, scales);
    rec.close();

    QFile f(path);
    QVERIFY(f.open(QIODevice::ReadOnly));
    const QByteArray bytes = f.readAll();
    f.close();
    QVERIFY(bytes.startsWith(
        "# smc-workbench hardware recording, format 2, firmware \"fw \\\"q\\\", v1\\nline2\\\\x\\t\\u0001 "));

    Recording r;
    QString err;
    QVERIFY2(read_recording(path, r, err), qPrintable(err));
    QCOMPARE(r.firmware_id, id);
    QCOMPARE(r.tick_Hz, 5000u);
    QCOMPARE(r.channels.size(), channels.size());
    for (std::size_t c = 0; c < channels.size(); ++c) {
      QCOMPARE(r.channels[c].name, channels[c].name);
      QCOMPARE(r.channels[c].unit, channels[c].unit);
    }
    QCOMPARE(r.ticks, (std::vector<std::uint64_t>{10, 11}));
    QCOMPARE(r.columns[3][1], 8.0);
    QVERIFY(std::isnan(r.columns[1][0]));
    QVERIFY(!r.truncated_last_line);

    // A damaged row names its line, counting the line break inside the quoted header field.
    QVERIFY(f.open(QIODevice::Append));
    f.write("12,zz,1,2,3,4\n");
    f.close();
    QVERIFY(!read_recording(path, r, err));
    QVERIFY2(err.contains(QStringLiteral(":6:")), qPrintable(err));
  }

  void olderRecordingsStillRead() {
    const QByteArray old =
        "# smc-workbench hardware recording, firmware \"smc-target 0.2.0\", tick_Hz 5000\n"
        "tick,t [s],theta_ref [rad],i_qse_ref [A]\n"
        "7,0.0000000,0.5,-1.25\n8,0.0002000,0.25,nan\n";
    Recording r;
    QString err;
    QVERIFY2(parse_recording(old, QStringLiteral("old.csv"), r, err), qPrintable(err));
    QCOMPARE(r.firmware_id, QStringLiteral("smc-target 0.2.0"));
    QCOMPARE(r.channels.size(), std::size_t{2});
    QCOMPARE(r.channels[1].name, QStringLiteral("i_qse_ref"));
    QCOMPARE(r.columns[1][0], -1.25);
    QVERIFY(std::isnan(r.columns[1][1]));  // what to_chars writes for a NaN reads back
  }

  void formatTwoCarriesFirstTickAndTheEnd() {
    const QByteArray v2 =
        "# smc-workbench hardware recording, format 2, firmware \"fw\", tick_Hz 5000, first_tick 100\n"
        "tick,t [s],a [rad]\n"
        "104,0.0008000,1.5\n"
        "# end \"completed\", confirmed 1, samples_expected 8, samples_received 1, samples_missing 7, "
        "frames_expected 2, frames_lost 1, last_tick 107\n";
    Recording r;
    QString err;
    QVERIFY2(parse_recording(v2, QStringLiteral("v2.csv"), r, err), qPrintable(err));
    QCOMPARE(r.format, 2);
    QCOMPARE(r.first_tick, std::optional<std::uint64_t>{100});
    QCOMPARE(r.ticks, (std::vector<std::uint64_t>{104}));
    QVERIFY(r.end.has_value());
    QCOMPARE(r.end->end, QStringLiteral("completed"));
    QCOMPARE(r.end->samples_missing, std::uint64_t{7});
    QCOMPARE(r.end->last_tick, std::uint64_t{107});
    // Cut before its end line (a crash): the rows read, no end.
    QVERIFY(parse_recording(v2.left(v2.indexOf("# end")), QStringLiteral("v2.csv"), r, err));
    QVERIFY(!r.end.has_value());
    // A damaged end line names its line; a newer format is refused by name; format 2 needs first_tick.
    QByteArray bad = v2;
    bad.replace("samples_missing 7", "samples_missing x");
    QVERIFY(!parse_recording(bad, QStringLiteral("v2.csv"), r, err));
    QVERIFY2(err.contains(QStringLiteral("v2.csv:4:")), qPrintable(err));
    bad = v2;
    bad.replace("format 2", "format 3");
    QVERIFY(!parse_recording(bad, QStringLiteral("v3.csv"), r, err));
    QVERIFY2(err.contains(QStringLiteral("format 3")) && err.contains(QStringLiteral("1 to 2")),
             qPrintable(err));
    bad = v2;
    bad.replace(", first_tick 100", "");
    QVERIFY(!parse_recording(bad, QStringLiteral("v2.csv"), r, err));
    QVERIFY2(err.contains(QStringLiteral("first_tick")), qPrintable(err));
  }

  void badHeadersAreRefused() {
    Recording r;
    QString err;
    const QByteArray cases[] = {
        "",
        "# smc-workbench hardware recording\n",
        "# smc-workbench hardware recording, firmware \"x\", tick_Hz 0\ntick,t [s]\n",
        "# smc-workbench hardware recording, firmware \"x\", tick_Hz 99999999999\ntick,t [s]\n",
        "# smc-workbench hardware recording, firmware \"x, tick_Hz 10\ntick,t [s]\n",
        "# smc-workbench hardware recording, firmware \"x\", tick_Hz 10\ntick,\"t [s]\n",
        "# smc-workbench hardware recording, firmware \"x\", tick_Hz 10\ntick,t [s],novalue\n",
    };
    for (const auto& c : cases) QVERIFY2(!parse_recording(c, QStringLiteral("f"), r, err), c.constData());
  }

  void aRecordingThatCannotFitIsRefusedAndADiskFullEndsIt() {
    QTemporaryDir dir;
    const QString mnt = dir.filePath(QStringLiteral("small"));
    QVERIFY(QDir().mkpath(mnt));
    QProcess mount;
    mount.start(QStringLiteral("mount"), {"-t", "tmpfs", "-o", "size=1m", "tmpfs", mnt});
    if (!mount.waitForFinished(10000) || mount.exitStatus() != QProcess::NormalExit || mount.exitCode() != 0)
      QSKIP("cannot mount a small tmpfs here (needs root)");
    struct Unmount {
      QString m;
      ~Unmount() { QProcess::execute(QStringLiteral("umount"), {m}); }
    } unmount{mnt};
    const QString path = mnt + QStringLiteral("/r.csv");
    const std::vector<RecordedChannel> channels = {{"a", "rad"}, {"b", "A"}, {"c", "V"}, {"d", "s"}};
    TelemetryRecorder rec;
    // Unknown length: the 64 MiB reserve; 1e6 samples: 1e6 x 104 bytes. Both above 1 MiB.
    QVERIFY(!rec.open(path, channels, 5000, "fw", 0));
    QVERIFY2(rec.error().contains("not enough free space") && rec.error().contains("67108864 needed"),
             qPrintable(rec.error()));
    QVERIFY(!rec.open(path, channels, 5000, "fw", 0, 1000000));
    QVERIFY2(rec.error().contains("bytes free") && rec.error().contains("1000000 samples x 104 bytes"),
             qPrintable(rec.error()));
    QVERIFY(!QFile::exists(path));  // refused before anything was truncated
    // A target that sends more than announced fills the disk: the recording ends with an error.
    QVERIFY2(rec.open(path, channels, 5000, "fw", 0, 100), qPrintable(rec.error()));
    std::vector<float> values(4 * 100);
    for (std::size_t i = 0; i < values.size(); ++i) values[i] = 1.0f / static_cast<float>(i + 3);
    const float scales[] = {1.0f, 1.0f, 1.0f, 1.0f};
    std::uint64_t appended = 0;
    for (int block = 0; block < 2000 && rec.is_open(); ++block) {
      rec.append(appended, 1, 4, 100, values.data(), scales);
      appended += 100;
      rec.flush();
    }
    QVERIFY2(!rec.is_open(), "the 1 MiB file system never filled");
    QVERIFY2(rec.error().contains("write error") && rec.error().contains(path), qPrintable(rec.error()));
    rec.close();
    Recording r;
    QString err;
    QVERIFY2(read_recording(path, r, err), qPrintable(err));
    QVERIFY(!r.ticks.empty());
    QVERIFY(r.ticks.size() < appended);
    QCOMPARE(r.columns.size(), std::size_t{4});
    QCOMPARE(static_cast<float>(r.columns[0][1]), values[4]);  // row 1, channel 0
  }
};

QTEST_GUILESS_MAIN(TestRecording)
#include "test_recording.moc"
