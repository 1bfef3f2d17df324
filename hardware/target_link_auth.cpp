// TargetLink: the authentication step of the handshake (protocol/auth.h, target_link.h). The key
// stays in KeyAuth; no message here carries key bytes.
#include "hardware/key_auth.h"
#include "hardware/target_link.h"
#include "hardware/target_link_internal.h"

namespace smc::hardware {

using namespace smc::protocol;

bool TargetLink::load_key(QString& error) {
  key_ = std::make_unique<KeyAuth>();
  if (options_.key_file.isEmpty()) return true;
  std::string why;
  if (key_->load(options_.key_file.toStdString(), why)) return true;
  error = QString::fromStdString(why);
  return false;
}

void TargetLink::on_message(const AuthChallenge& c) {
  if (state_ != LinkState::handshaking || !got_hello_) return;
  const bool i_have_key = key_ && key_->has_key();
  if ((c.flags & kAuthKey) == 0) {
    // A target without a key cannot prove itself: with a key configured we do not trust it.
    QString why;
    if (i_have_key)
      why = QStringLiteral(
          "the target has no key: it cannot be authenticated (remove the key file for a "
          "target on a local link)");
    else if ((c.flags & kAuthRequired) != 0)
      why = QStringLiteral(
          "the target refuses control without authentication but has no key (start it "
          "with --key-file)");
    if (!why.isEmpty()) {
      want_connected_ = false;
      go_down(why);
      return;
    }
    auth_done_ = true;
    maybe_finish_handshake();
    return;
  }
  if (!i_have_key) {
    want_connected_ = false;
    go_down(QStringLiteral("the target requires authentication: give the link its key file (--key-file)"));
    return;
  }
  // Each challenge is answered once, with a fresh nonce of ours; a repeated HELLO brings a new one.
  request_done();  // the HELLO is answered: no more repeats (each would void this challenge)
  AuthResponse r;
  key_->random(r.host_nonce);
  auth_mac(*key_, AuthProver::host, c.nonce, r.host_nonce, sent_hello_, target_hello_, r.mac);
  auth_pending_.push_back({c.nonce, r.host_nonce});
  send_frame(frame_of(r));
}

void TargetLink::on_message(const AuthResult& r) {
  if (state_ != LinkState::handshaking || auth_pending_.isEmpty()) return;
  const auto [target_nonce, host_nonce] = auth_pending_.takeFirst();  // answers come in order
  if (r.verdict != AuthVerdict::ok) {
    if (!auth_pending_.isEmpty()) return;  // a newer challenge was answered: wait for its verdict
    want_connected_ = false;
    go_down(QStringLiteral("authentication failed: %1 (do both sides use the same key?)")
                .arg(QString::fromUtf8(describe(r.verdict))));
    return;
  }
  Mac expected{};
  auth_mac(*key_, AuthProver::target, target_nonce, host_nonce, sent_hello_, target_hello_, expected);
  if (!key_->equal(expected, r.mac)) {
    want_connected_ = false;
    go_down(QStringLiteral("the target's proof of the key is wrong: not the expected target"));
    return;
  }
  auth_pending_.clear();
  auth_done_ = true;
  maybe_finish_handshake();
}

}  // namespace smc::hardware
