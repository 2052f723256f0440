#pragma once
// Holland's learning classifier system (§3.1–§3.8): a message board, classifiers with one or more
// conditions, bidding by strength, specificity and support (eq. 3.3–3.5), rule taxes and the
// bucket brigade (§3.6). This is the economy alone, one tick at a time; the robot's host, the
// scenario keys and rule discovery build on it (the Holland issue, in parts).
//
// A tick, as §3.8 steps it: the detector message joins the internal messages the last tick's
// winners left on the board (step 1); every classifier whose conditions are all matched, each by
// some message, is eligible (step 2) and bids B = b·P·S(t−1)·(1+U) (eq. 3.3); up to q winners are
// drawn by roulette wheel (eq. 3.5), without replacement (step 3); they post their actions, a
// '#' passing the matched message's bit through (steps 4–5); then credit (step 6): each winner
// pays its bid to the suppliers of the messages it matched, in equal shares (a share for a
// detector message leaves the economy); every classifier pays the head tax, every bidder the bid
// tax and every winner the producer tax, which grows with its wins. The environment's payoff goes
// to the classifiers that posted the tick's external messages.
//
// Every amount of a tick is computed from the strengths at its start, S(t−1), so the order of
// the payments does not matter, and each classifier's account is kept: over any run, the total
// change of strength is the payoff minus the taxes minus what was paid for detector messages
// (the payments between classifiers are transfers).
#include "dqlcs/core/classifier.hpp"

#include <cstdint>
#include <functional>
#include <vector>

namespace dqlcs {

/// A classifier of the LCS (§3.5): conditions and action are strings of the message length.
struct BbaClassifier {
  std::vector<Condition> conditions; ///< k ≥ 1, each of the message length; all must be matched
  Condition action;                  ///< of the message length; '#' passes the matched bit through
  bool external = true;              ///< tag: external actions go to the effectors, internal ones stay
  double strength = 10.0;            ///< S
  std::uint64_t wins = 0;            ///< bids won; the producer tax grows with them
};

/// Specificity, eq. 3.4: the specified (non-#) condition bits over l·k.
double specificity(const BbaClassifier& c);

/// A message on the board (§3.4).
struct BbaMessage {
  std::uint32_t bits = 0;
  std::uint32_t supplier = 0; ///< the posting classifier's number (1-based); 0: the detectors
  bool operator==(const BbaMessage&) const = default;
};

struct BbaParams {
  std::uint32_t board_size = 1; ///< q: winners a tick (§3.4); the detector message needs no slot
  double bid = 0.1;             ///< b of eq. 3.3, 0 < b < 1
  double head_tax = 0.0;        ///< fraction of S every classifier pays every tick
  double bid_tax = 0.0;         ///< fraction of S every bidder pays
  double producer_tax = 0.0;    ///< fraction of S a winner pays for each of its wins so far
};

/// One classifier's account in one tick (what trajectory.csv will show).
struct BbaEntry {
  std::uint32_t classifier = 0; ///< 0-based
  double before = 0.0, after = 0.0;
  double bid_paid = 0.0;
  double taxes = 0.0;
  double received = 0.0; ///< from the consumers of its last messages
  double payoff = 0.0;
};

struct BbaTick {
  std::vector<std::uint32_t> eligible; ///< 0-based, in list order
  std::vector<double> bids;            ///< per eligible
  std::vector<std::uint32_t> winners;  ///< in the order drawn
  std::vector<BbaMessage> posted;      ///< the winners' messages, in that order
  std::vector<std::uint32_t> effector; ///< the external messages' bits, for the output interface
  std::vector<BbaEntry> accounts;      ///< every classifier whose strength changed
};

class BucketBrigade {
public:
  BucketBrigade(std::uint8_t message_bits, std::vector<BbaClassifier> classifiers, BbaParams params);

  /// One execution cycle for the detector message `detected`. `draw` gives uniform numbers in
  /// [0, 1) for the roulette wheel, one a winner.
  BbaTick tick(std::uint32_t detected, const std::function<double()>& draw);
  /// The environment's payoff for the last tick's external messages, in equal shares to the
  /// classifiers that posted them; its accounts.
  std::vector<BbaEntry> payoff(double amount);
  /// A trial's end: the board is wiped, no support carries over.
  void end_trial();

  [[nodiscard]] const std::vector<BbaClassifier>& classifiers() const { return rules_; }
  [[nodiscard]] const std::vector<BbaMessage>& board() const { return internal_; }
  /// Since construction: payoff received, taxes paid, bids paid for detector messages.
  [[nodiscard]] double total_payoff() const { return payoff_total_; }
  [[nodiscard]] double total_taxes() const { return taxes_total_; }
  [[nodiscard]] double total_paid_to_detectors() const { return to_detectors_total_; }

private:
  std::uint8_t bits_;
  std::uint32_t mask_;
  std::vector<BbaClassifier> rules_;
  BbaParams params_;
  std::vector<BbaMessage> internal_;         ///< the last winners' internal messages
  std::vector<double> last_bid_;             ///< per classifier: its winning bid last tick (0: it did not win)
  std::vector<std::uint32_t> last_external_; ///< who posted the last tick's external messages
  double payoff_total_ = 0.0, taxes_total_ = 0.0, to_detectors_total_ = 0.0;
};

} // namespace dqlcs
