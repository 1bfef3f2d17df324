// TargetSession against a fake backend (target_rig.h): the target side of docs/protocol.md ("Target
// behaviour") before a run - handshake gating, schema mismatch, heartbeats, parameter writes (refused,
// busy, read_only, gains staged to the next tick), SET_REFERENCE all-or-nothing, SELECT_CONTROLLER.
// Runs are in test_target_run.cpp.
#include "target_rig.h"

class TestTargetSession : public QObject {
  Q_OBJECT
 private slots:
  void handshakeGatesCommands() {
    Rig r;
    QVERIFY(!r.session.handshaken());
    r.send(ParamRead{{ParamTable::controller_gains, 0}});
    Status s = r.sink.status();
    QCOMPARE(s.answers, std::uint8_t{0x10});
    QCOMPARE(s.result, CommandResult::not_ready);
    r.send(ParamWrite{{ParamTable::controller_gains, 0}, 2.0});
    s = r.sink.status();
    QCOMPARE(s.answers, std::uint8_t{0x11});
    QCOMPARE(s.result, CommandResult::not_ready);
    r.send(SelectController{ControllerKind::ppi});
    QCOMPARE(r.sink.status().result, CommandResult::not_ready);
    r.send(StartRun{});
    QCOMPARE(r.sink.status().result, CommandResult::not_ready);
    r.send(Stop{});  // STOP always wins, even before a handshake
    QCOMPARE(r.sink.status().result, CommandResult::ok);
    QCOMPARE(r.backend.begins, 0);

    r.send(host_hello());
    Hello h;
    QVERIFY(r.sink.next(h));
    QCOMPARE(h.role, Role::target);
    QCOMPARE(h.schema_hash, schema_hash());
    QCOMPARE(h.tick_Hz, 5000u);
    QCOMPARE(h.max_payload, std::uint16_t{1024});
    QCOMPARE(QByteArray(h.firmware_id.c_str()), QByteArray("fake target"));
    TelemetryHeader th;
    QVERIFY(r.sink.next(th));
    QVERIFY(th == r.backend.header_);
    AuthChallenge c;  // no key, not required (a loopback target): nothing to answer
    QVERIFY(r.sink.next(c));
    QCOMPARE(c.flags, std::uint8_t{0});
    QVERIFY(r.sink.frames.empty());
    QVERIFY(r.session.handshaken());
    r.send(ParamRead{id_of("hosm_W")});
    ParamValue v;
    QVERIFY(r.sink.next(v));
    QCOMPARE(v.status, ParamStatus::ok);
    QCOMPARE(v.value, 8.0);
    QVERIFY(r.sink.whole_frames);
  }

  void schemaMismatchIsAnsweredButNotReady() {
    Rig r;
    r.send(host_hello(schema_hash() + 1));
    Hello h;
    QVERIFY(r.sink.next(h));  // answered, so the host can show the reason
    TelemetryHeader th;
    QVERIFY(r.sink.next(th));
    QVERIFY(!r.session.handshaken());
    r.send(SelectController{ControllerKind::sgn});
    QCOMPARE(r.sink.status().result, CommandResult::not_ready);
    QCOMPARE(r.session.controller(), ControllerKind::hosm);
    r.handshake();
    QVERIFY(r.session.handshaken());
    Hello loop = host_hello();
    loop.role = Role::target;  // a loopback: our own HELLO
    r.send(loop);
    QVERIFY(!r.session.handshaken());
    r.sink.frames.clear();
    r.send(SelectController{ControllerKind::sgn});
    QCOMPARE(r.sink.status().result, CommandResult::not_ready);
  }

  void heartbeatIsEchoed() {
    Rig r;
    for (const std::uint32_t c : {0u, 1u, 0xDEADBEEFu}) {  // before the handshake too
      r.send(Heartbeat{c});
      Heartbeat back;
      QVERIFY(r.sink.next(back));
      QCOMPARE(back.counter, c);
    }
    QVERIFY(r.sink.frames.empty());
  }

  void paramWrites() {
    Rig r;
    r.handshake();
    const ParamId w = id_of("hosm_W");
    ParamValue v;
    r.send(ParamWrite{w, 9.0});
    QVERIFY(r.sink.next(v));
    QCOMPARE(v.status, ParamStatus::ok);
    QCOMPARE(v.value, 9.0);
    r.send(ParamWrite{w, 2e4});  // (0, 1e4]
    QVERIFY(r.sink.next(v));
    QCOMPARE(v.status, ParamStatus::above_max);
    QCOMPARE(v.value, 9.0);  // unchanged
    r.send(ParamWrite{w, std::nan("")});
    QVERIFY(r.sink.next(v));
    QCOMPARE(v.status, ParamStatus::not_a_number);
    QCOMPARE(v.value, 9.0);
    r.send(ParamWrite{{ParamTable::controller_gains, 9999}, 1.0});
    QVERIFY(r.sink.next(v));
    QCOMPARE(v.status, ParamStatus::unknown_row);
    r.send(ParamWrite{{static_cast<ParamTable>(7), 0}, 1.0});
    QVERIFY(r.sink.next(v));
    QCOMPARE(v.status, ParamStatus::unknown_table);
    QCOMPARE(r.session.params().gains.hosm_W, smc::control::real_t(9));

    // read_only: the backend's own rule, after the table's range check.
    const ParamId fi = id_of("f_current_Hz");
    r.send(ParamWrite{fi, 20000.0});
    QVERIFY(r.sink.next(v));
    QCOMPARE(v.status, ParamStatus::read_only);
    QCOMPARE(v.value, 10000.0);
    r.send(ParamWrite{fi, 1e9});  // the range check comes first
    QVERIFY(r.sink.next(v));
    QCOMPARE(v.status, ParamStatus::above_max);
    r.send(ParamWrite{fi, 10000.0});
    QVERIFY(r.sink.next(v));
    QCOMPARE(v.status, ParamStatus::ok);

    // During a run: drive and reference busy (unchanged), gains accepted.
    const ParamId ids = id_of("i_dse_ref_A");
    const ParamId amp = id_of("cos_A_rad");
    QVERIFY(r.start(1, 0));
    r.send(ParamWrite{ids, 5.0});
    QVERIFY(r.sink.next(v));
    QCOMPARE(v.status, ParamStatus::busy);
    QCOMPARE(v.value, 8.8);
    r.send(ParamWrite{amp, 1.0});
    QVERIFY(r.sink.next(v));
    QCOMPARE(v.status, ParamStatus::busy);
    QCOMPARE(v.value, 2.5);
    r.send(ParamWrite{w, 7.0});
    QVERIFY(r.sink.next(v));
    QCOMPARE(v.status, ParamStatus::ok);
    QCOMPARE(v.value, 7.0);
    r.send(ParamRead{ids});
    QVERIFY(r.sink.next(v));
    QCOMPARE(v.value, 8.8);
  }

  void gainWriteAppliesAtTheNextTick() {
    Rig r;
    r.handshake();
    QVERIFY(r.start(1, 1));  // one sample per frame: each tick's values in its own frame
    r.ticks(3);
    r.send(ParamWrite{id_of("hosm_W"), 5.0});
    QCOMPARE(r.backend.gain_sets, 0);  // staged, not applied between ticks
    QCOMPARE(r.backend.gains.hosm_W, smc::control::real_t(8));
    r.ticks(2);
    QCOMPARE(r.backend.gain_sets, 1);  // once, at the first boundary
    std::vector<float> w;
    while (!r.sink.frames.empty()) {
      Telemetry t;
      if (r.sink.frames.front().type == 0x41 && r.sink.next(t))
        w.push_back(t.value(0, 2));
      else
        r.sink.frames.pop_front();
    }
    QCOMPARE(w, (std::vector<float>{8, 8, 8, 5, 5}));  // tick 3 (the 4th) already runs with the new gain
  }

  void setReferenceAllOrNothing() {
    Rig r;
    r.handshake();
    SetReference m;
    m.params.cos_A_rad = 1.0;
    m.params.cos_T_s = 0.0;  // (0, 1e3]: invalid
    r.send(m);
    Status s = r.sink.status();
    QCOMPARE(s.answers, std::uint8_t{0x21});
    QCOMPARE(s.result, CommandResult::invalid_value);
    QCOMPARE(r.session.params().reference.cos_A_rad, smc::control::real_t(2.5));  // none applied
    m.params.cos_T_s = 2.0;
    m.params.ref_kind = 2;
    r.send(m);
    QCOMPARE(r.sink.status().result, CommandResult::ok);
    QCOMPARE(r.session.params().reference.cos_A_rad, smc::control::real_t(1));
    QCOMPARE(r.session.params().reference.cos_T_s, smc::control::real_t(2));
    QCOMPARE(r.session.params().reference.ref_kind, smc::control::real_t(2));
    QVERIFY(r.start(1, 0));
    r.send(SetReference{});
    QCOMPARE(r.sink.status().result, CommandResult::busy);
    QCOMPARE(r.session.params().reference.cos_A_rad, smc::control::real_t(1));
  }

  void selectController() {
    Rig r;
    r.handshake();
    r.send(SelectController{ControllerKind::slotine});
    Status s = r.sink.status();
    QCOMPARE(s.answers, std::uint8_t{0x20});
    QCOMPARE(s.result, CommandResult::ok);
    QCOMPARE(s.controller, ControllerKind::slotine);
    QVERIFY(r.start(1, 0));
    QCOMPARE(r.backend.run_kind, ControllerKind::slotine);
    r.send(SelectController{ControllerKind::ppi});
    QCOMPARE(r.sink.status().result, CommandResult::busy);
    QCOMPARE(r.session.controller(), ControllerKind::slotine);
  }
};

QTEST_APPLESS_MAIN(TestTargetSession)
#include "test_target_session.moc"
