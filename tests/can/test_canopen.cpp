// SPDX-License-Identifier: MIT
// CANopen frame encoding byte by byte, the CiA 402 statusword decoding, and the simulated
// drive's state machine.
#include <gtest/gtest.h>

#include <vector>

#include "drivers/can/canopen.h"
#include "drivers/can/sim_drive.h"

namespace lrnav::can {
namespace {

std::vector<uint8_t> bytes(const CanFrame& f) { return {f.data.begin(), f.data.begin() + f.len}; }

TEST(CanOpen, NmtAndHeartbeat) {
  const CanFrame s = nmt(NmtCommand::start, 5);
  EXPECT_EQ(s.id, 0x000u);
  EXPECT_EQ(bytes(s), (std::vector<uint8_t>{0x01, 0x05}));
  EXPECT_EQ(bytes(nmt(NmtCommand::pre_operational, 0)), (std::vector<uint8_t>{0x80, 0x00}));
  const CanFrame h = heartbeat(3, NmtState::operational);
  EXPECT_EQ(h.id, 0x703u);
  EXPECT_EQ(bytes(h), std::vector<uint8_t>{0x05});
}

TEST(CanOpen, ExpeditedSdoDownload) {
  const CanFrame m = sdo_download(1, 0x6060, 0, 3, 1);
  EXPECT_EQ(m.id, 0x601u);
  EXPECT_EQ(bytes(m), (std::vector<uint8_t>{0x2F, 0x60, 0x60, 0x00, 0x03, 0x00, 0x00, 0x00}));
  EXPECT_EQ(bytes(sdo_download(2, 0x1017, 0, 100, 2)),
            (std::vector<uint8_t>{0x2B, 0x17, 0x10, 0x00, 0x64, 0x00, 0x00, 0x00}));
  EXPECT_EQ(bytes(sdo_download(2, 0x1600, 1, 0x60400010u, 4)),
            (std::vector<uint8_t>{0x23, 0x00, 0x16, 0x01, 0x10, 0x00, 0x40, 0x60}));
  SdoRequest r;
  ASSERT_TRUE(decode_sdo_download(sdo_download(2, 0x1017, 0, 0x12345678u, 2), r));
  EXPECT_EQ(r.index, 0x1017);
  EXPECT_EQ(r.size, 2);
  EXPECT_EQ(r.value, 0x5678u);
  uint16_t idx = 0;
  uint8_t sub = 0;
  uint32_t code = 0;
  EXPECT_EQ(decode_sdo_reply(sdo_download_ok(1, 0x6060, 0), idx, sub, code), SdoReply::ok);
  EXPECT_EQ(idx, 0x6060);
  const CanFrame a = sdo_abort(1, 0x2000, 1, 0x06020000u);
  EXPECT_EQ(a.id, 0x581u);
  EXPECT_EQ(decode_sdo_reply(a, idx, sub, code), SdoReply::abort);
  EXPECT_EQ(code, 0x06020000u);
  EXPECT_EQ(sub, 1);
}

TEST(CanOpen, Pdos) {
  const CanFrame r = rpdo1(1, 0x000F, -1000);
  EXPECT_EQ(r.id, 0x201u);
  EXPECT_EQ(bytes(r), (std::vector<uint8_t>{0x0F, 0x00, 0x18, 0xFC, 0xFF, 0xFF}));
  uint16_t sw = 0;
  int32_t v = 0;
  const CanFrame t = tpdo1(2, 0x0627, 123456);
  EXPECT_EQ(t.id, 0x182u);
  ASSERT_TRUE(decode_tpdo1(t, sw, v));
  EXPECT_EQ(sw, 0x0627);
  EXPECT_EQ(v, 123456);
  CanFrame bad = t;
  bad.len = 4;
  EXPECT_FALSE(decode_tpdo1(bad, sw, v));
  EXPECT_EQ(node_of(t, kTpdo1Base), 2);
  EXPECT_EQ(node_of(t, kRpdo1Base), 0);
}

TEST(CanOpen, StatuswordStates) {
  EXPECT_EQ(decode_statusword(0x0000), DriveState::not_ready);
  EXPECT_EQ(decode_statusword(0x0250), DriveState::switch_on_disabled);
  EXPECT_EQ(decode_statusword(0x0231), DriveState::ready_to_switch_on);
  EXPECT_EQ(decode_statusword(0x0233), DriveState::switched_on);
  EXPECT_EQ(decode_statusword(0x0237), DriveState::operation_enabled);
  EXPECT_EQ(decode_statusword(0x0217), DriveState::quick_stop_active);
  EXPECT_EQ(decode_statusword(0x021F), DriveState::fault_reaction_active);
  EXPECT_EQ(decode_statusword(0x0218), DriveState::fault);
  for (DriveState s : {DriveState::not_ready, DriveState::switch_on_disabled, DriveState::ready_to_switch_on,
                       DriveState::switched_on, DriveState::operation_enabled, DriveState::quick_stop_active,
                       DriveState::fault_reaction_active, DriveState::fault})
    EXPECT_EQ(decode_statusword(encode_statusword(s)), s) << drive_state_name(s);
}

TEST(CanOpen, ConfigSequenceMapsThePdos) {
  SdoWrite seq[kConfigWrites];
  config_sequence(4, 100, 20, seq);
  EXPECT_EQ(seq[0].index, kModesOfOperation);
  EXPECT_EQ(seq[0].value, 3u);
  EXPECT_EQ(seq[2].value, 0x80000204u);
  EXPECT_EQ(seq[8].value, 0x204u);
  EXPECT_EQ(seq[16].value, 0x184u);
}

class Sink final : public FrameSink {
 public:
  void put(const CanFrame& f) override { frames.push_back(f); }
  std::vector<CanFrame> frames;
};

TEST(SimDrive, BootsConfiguresAndFollowsTheCia402StateMachine) {
  SimDrive d(1, 1e9);
  Sink out;
  d.power_on(0, out);
  ASSERT_EQ(out.frames.size(), 1u);
  EXPECT_EQ(out.frames[0].id, 0x701u);  // boot-up
  SdoWrite seq[kConfigWrites];
  config_sequence(1, 100, 20, seq);
  for (const SdoWrite& w : seq) d.on_frame(sdo_download(1, w.index, w.sub, w.value, w.size), 0, out);
  EXPECT_TRUE(d.mapping_ok());
  EXPECT_EQ(d.mode(), 3);
  EXPECT_EQ(d.heartbeat_ms(), 100);
  d.on_frame(sdo_download(1, 0x2222, 0, 1, 1), 0, out);
  uint16_t i;
  uint8_t s;
  uint32_t code = 0;
  EXPECT_EQ(decode_sdo_reply(out.frames.back(), i, s, code), SdoReply::abort);
  EXPECT_EQ(code, 0x06020000u);
  d.on_frame(nmt(NmtCommand::start, 1), 0, out);
  EXPECT_EQ(d.nmt_state(), NmtState::operational);
  d.on_frame(rpdo1(1, kCwEnableOperation, 500), 0, out);
  EXPECT_EQ(d.state(), DriveState::switch_on_disabled) << "15 must not enable from switch on disabled";
  for (uint16_t cw : {kCwShutdown, kCwSwitchOn, kCwEnableOperation}) d.on_frame(rpdo1(1, cw, 500), 0, out);
  EXPECT_EQ(d.state(), DriveState::operation_enabled);
  d.step(1000, out);
  d.step(2000, out);
  EXPECT_EQ(d.velocity(), 500);
  d.inject_fault(3000, out);
  EXPECT_EQ(d.state(), DriveState::fault);
  d.on_frame(rpdo1(1, kCwFaultReset, 0), 4000, out);
  EXPECT_EQ(d.state(), DriveState::switch_on_disabled);
}

}  // namespace
}  // namespace lrnav::can
