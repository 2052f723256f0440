#pragma once
// Holland's learning classifier system (§3.1–§3.8): a message board, classifiers with one or more
// conditions, bidding by strength, specificity and support (eq. 3.3–3.5), rule taxes and the
// bucket brigade (§3.6), with rule discovery (§3.7: covering and the genetic algorithm). This is
// the learner alone, one tick at a time; the robot's host and the scenario keys build on it.
//
// A tick, as §3.8 steps it: the detector message joins the internal messages the last tick's
// winners left on the board (step 1); every classifier whose conditions are all matched, each by
// some message, is eligible (step 2) and bids B = b·P·S(t−1)·(1+U) (eq. 3.3); up to q winners are
// drawn by roulette wheel (eq. 3.5), without replacement, uniformly when every bid left is 0: one
// external classifier first, drawn among the eligible external ones, as the output interface
// effects one message a tick and the robot acts every tick, then q − 1 internal ones (step 3); they post their actions,
// a '#' passing the matched message's bit through (steps 4–5); then credit (step 6): each winner pays its bid to the
// suppliers of the messages it matched, in equal shares (a share for a detector message leaves the economy); every
// classifier pays the head tax, every bidder the bid tax and every winner the producer tax, which grows with its wins.
// The environment's payoff goes to the classifiers that posted the tick's external messages.
//
// The triggered chaining operator (§3.7.3), when `chaining` > 0, runs in the credit step: a
// classifier C2 that won the last tick and made a profit on it (the environment's payoff for its
// post and what this tick's consumers paid it exceed its bid), and a classifier C1 that won the
// tick before C2's and whose internal message C2 did not read (not coupled to it), trigger it. It
// makes a coupled pair: C1' with C1's conditions posting a new internal message M (the lowest no
// internal classifier of the list posts), and C2' with C2's conditions (an internal one among them
// dropped) and a condition reading M alone, posting C2's action; each with its model's strength.
// At most one pair a tick, and none for a C1 and C2 an earlier pair was made of.
//
// Every amount of a tick is computed from the strengths at its start, S(t−1), so the order of
// the payments does not matter, and each classifier's account is kept: over any run, the total
// change of strength is the payoff minus the taxes minus what was paid for detector messages
// (the payments between classifiers are transfers), plus what sharing brought in (a group's
// merges, sharing.hpp).
#include "dqlcs/core/classifier.hpp"

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace dqlcs {

/// Which messages a condition reads: the tag of §3.5, held beside the message's bits, since the
/// detectors fill every bit of a message. Written before a condition as "d:" or "i:".
enum class MessageTag : std::uint8_t {
  any,      ///< the detectors' message and the internal ones alike (Holland's untagged system)
  detector, ///< the detectors' message only ("d:")
  internal, ///< an internal message only ("i:"), as the conditions the chaining operator makes
};

/// One condition of a bucket-brigade classifier: a pattern over {0,1,#} and its tag.
struct BbaCondition : Condition {
  MessageTag reads = MessageTag::any;
  BbaCondition() = default;
  BbaCondition(Condition c, MessageTag tag = MessageTag::any) // NOLINT(google-explicit-constructor)
      : Condition(c), reads(tag) {}
  /// Parses "01#1", "d:01#1" or "i:01#1"; nullopt otherwise.
  static std::optional<BbaCondition> parse(std::string_view text);
  /// The pattern with its tag, as parse() reads it.
  [[nodiscard]] std::string tagged() const;
  /// Whether it reads `message`, the detectors' message when `detector`.
  [[nodiscard]] bool reads_message(std::uint32_t message, bool detector) const {
    return (reads == MessageTag::any || (reads == MessageTag::detector) == detector) && matches(message);
  }
  bool operator==(const BbaCondition&) const = default;
};

/// A classifier of the LCS (§3.5): conditions and action are strings of the message length.
struct BbaClassifier {
  std::vector<BbaCondition> conditions; ///< k ≥ 1, each of the message length; all must be matched
  Condition action;                     ///< of the message length; '#' passes the matched bit through
  bool external = true;                 ///< tag: external actions go to the effectors, internal ones stay
  double strength = 10.0;               ///< S
  std::uint64_t wins = 0;               ///< bids won; the producer tax grows with them
  std::uint64_t born = 0;               ///< the tick of its birth by rule discovery (0: in the list from the start)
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
  /// §3.6.2: a classifier whose external message changed the environment is the supplier of the
  /// detectors' next message, so the next tick's winners on that message pay it (the chain runs
  /// through the world). false: the detectors' messages have supplier 0 (§3.4's footnote) and
  /// what is paid for them leaves the economy.
  bool environment_suppliers = true;
  bool learning = true; ///< false: frozen, the highest bids win (first on ties), no strength changes
  // Rule discovery (§3.7): off by default, as a list of every rule needs none.
  bool cover = false;                               ///< the cover-detector and cover-effector operators (§3.7.1)
  RuleDiscovery discovery{.cover_hash = 1.0 / 3.0}; ///< list bound, covering's '#', the genetic algorithm
  double initial_strength = 10.0;                   ///< a covering classifier's strength
  /// The triggered chaining operator (§3.7.3): the chance that it fires when triggered (0: off).
  /// On, the conditions covering makes read the detectors' message only ("d:"), so that the
  /// internal messages it creates are read by the conditions made for them alone.
  double chaining = 0.0;
  /// false: a control for the chaining operator, whose C2' is a copy of C2 that does not read
  /// C1''s message (the pair is not coupled), to tell what the coupling does from what a copy of
  /// a profitable classifier does.
  bool chaining_couples = true;
  /// What the conditions of the list's first classifiers and of covering read: the detectors'
  /// message only while the chaining operator makes internal messages, any message otherwise.
  [[nodiscard]] MessageTag list_reads() const { return chaining > 0.0 ? MessageTag::detector : MessageTag::any; }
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

/// A classifier made by rule discovery, and the one it took the place of.
struct BbaBirth {
  enum class By : std::uint8_t { cover_detector, cover_effector, genetic, chaining };
  By by = By::cover_detector;
  std::uint32_t classifier = 0;      ///< its place in the list
  double strength = 0.0;             ///< what it was born with
  std::optional<BbaClassifier> died; ///< what was there before (nullopt: the list grew)
};

struct BbaTick {
  std::vector<BbaBirth> births;        ///< covering (before the bids) and the genetic step (after)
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
  /// [0, 1), taken in this order: covering's (a condition's bits, from the leftmost, one each
  /// while `cover_hash` > 0; then the action's), the roulette wheel's, one a winner, the chaining
  /// operator's (one a triggering pair, in winner order, while 0 < `chaining` < 1, until one
  /// fires), and the genetic step's (see genetic_step).
  BbaTick tick(std::uint32_t detected, const std::function<double()>& draw);
  /// The environment's payoff for the last tick's external messages, in equal shares to the
  /// classifiers that posted them; its accounts.
  std::vector<BbaEntry> payoff(double amount);
  /// A trial's end: the board is wiped, no support carries over.
  void end_trial();
  /// The last tick's external messages did not reach the effectors: they earn no payoff and
  /// supply no detector message.
  void withdraw_external() { last_external_.clear(); }
  /// The genetic algorithm's step (§3.7.2), which tick() runs every `ga_period` ticks: two
  /// parents drawn in proportion to strength (two draws, the second among the others; uniformly
  /// when every strength is 0); with
  /// chance `crossover` (a draw), their genomes (conditions, then action) swap tails at a point
  /// drawn over 1..L−1; each symbol of each offspring, in order, changes with chance `mutation`
  /// (a draw; a second picks which of the other two symbols); each offspring, with the parents'
  /// mean strength, takes the place of the weakest classifier (first on ties) that is neither a
  /// parent nor the other offspring, or grows the list while it is below capacity.
  std::vector<BbaBirth> genetic_step(const std::function<double()>& draw);

  [[nodiscard]] const std::vector<BbaClassifier>& classifiers() const { return rules_; }
  [[nodiscard]] const std::vector<BbaMessage>& board() const { return internal_; }
  /// Since construction: payoff received, taxes paid, bids paid for detector messages, and the
  /// strength that rule discovery brought in with births and took out with deaths.
  [[nodiscard]] double total_payoff() const { return payoff_total_; }
  [[nodiscard]] double total_taxes() const { return taxes_total_; }
  [[nodiscard]] double total_paid_to_detectors() const { return to_detectors_total_; }
  [[nodiscard]] double total_born() const { return born_total_; }
  [[nodiscard]] double total_died() const { return died_total_; }
  /// The strength other robots' classifiers brought in by merges (§4.2.1; negative when a merge
  /// lowered a strength): the books then read start + payoff − taxes − to_detectors + born − died
  /// + shared.
  [[nodiscard]] double total_shared() const { return shared_total_; }
  /// Between ticks: classifier `i` (0-based) takes strength `s` from a classifier another robot
  /// sent (sharing.hpp); the change goes to the books as shared.
  void receive_strength(std::uint32_t i, double s);
  /// Everything of the economy a run carries across trials besides the list (for a checkpoint).
  struct Ledger {
    std::uint64_t ticks = 0;
    double start = 0.0; ///< the list's total strength when the economy began
    double payoff = 0.0, taxes = 0.0, to_detectors = 0.0, born = 0.0, died = 0.0;
    double shared = 0.0;                    ///< total_shared()
    std::uint64_t births[4] = {0, 0, 0, 0}; ///< by BbaBirth::By
    std::uint64_t deaths = 0;
    bool operator==(const Ledger&) const = default;
  };
  [[nodiscard]] Ledger ledger() const;
  /// Between trials: the list back, and the ledger as a checkpoint saved it (nullopt: a fresh
  /// economy begins with this list, a warm start).
  void restore(std::vector<BbaClassifier> classifiers, const std::optional<Ledger>& l);
  /// The list's total strength now.
  [[nodiscard]] double total_strength() const;
  std::vector<BbaClassifier>& classifiers() { return rules_; }
  [[nodiscard]] const BbaParams& params() const { return params_; }
  void set_learning(bool on) { params_.learning = on; }

private:
  /// A winner of the last tick, as the chaining operator looks back at it.
  struct Activation {
    std::uint32_t classifier = 0;         ///< 0-based
    double bid = 0.0;                     ///< what it paid for its post
    double payoff = 0.0;                  ///< the environment's payoff for its post
    std::vector<std::uint32_t> suppliers; ///< who posted the internal messages it read (0-based): it is coupled to them
  };
  /// What a tick works on: the board (the internal messages, then the detectors' last), and for
  /// each eligible classifier, in BbaTick::eligible's order, the message each condition matched.
  struct Board {
    std::vector<BbaMessage> messages;
    std::vector<std::vector<std::size_t>> matched;
    [[nodiscard]] bool is_detectors(std::size_t msg) const { return msg + 1 == messages.size(); }
  };
  // The steps of tick(), in order (§3.4).
  /// Step 2: who is eligible, and which message each condition matched (the first that does).
  void match(Board& b, BbaTick& t) const;
  /// Covering (§3.7.1), when the board needs a classifier the list lacks.
  void cover(Board& b, BbaTick& t, const std::function<double()>& draw);
  /// Step 3: each eligible classifier's bid.
  void bid(const Board& b, BbaTick& t) const;
  /// The roulette wheel: the winners, as indexes into t.eligible.
  std::vector<std::size_t> auction(const BbaTick& t, const std::function<double()>& draw) const;
  /// Steps 4-5: the winners post; the next tick's internal messages and external posters.
  void post(const Board& b, const std::vector<std::size_t>& won, BbaTick& t, std::vector<BbaMessage>& internal,
            std::vector<std::uint32_t>& external) const;
  /// The suppliers eligible classifier `e` pays: those of its matched messages, each once.
  [[nodiscard]] std::vector<std::uint32_t> suppliers_of(const Board& b, std::size_t e) const;
  /// Step 6: bids paid to suppliers, taxes, the strengths after; every classifier's account.
  std::vector<BbaEntry> credit(const Board& b, const std::vector<std::size_t>& won, BbaTick& t);
  /// For the chaining operator: this tick's winners and the internal messages' suppliers they read.
  void remember_winners(const Board& b, const std::vector<std::size_t>& won, const BbaTick& t);
  /// The chaining operator's step (§3.7.3) on the tick's accounts; its births.
  std::vector<BbaBirth> chain(const std::vector<BbaEntry>& accounts, const std::vector<std::uint32_t>& winners,
                              const std::function<double()>& draw);
  /// The conditions of C2' for C2 and the message M: C2's but an internal one, then one reading M
  /// (without it, for the uncoupled control).
  [[nodiscard]] std::vector<BbaCondition> pair_conditions(const BbaClassifier& c2, std::uint32_t message) const;
  /// Whether the list holds a pair the chaining operator made of classifiers `c1` and `c2`.
  [[nodiscard]] bool chained(std::uint32_t c1, std::uint32_t c2) const;
  /// Puts `c` in the list: appended below capacity, else in place of the weakest not in `keep`.
  BbaBirth place(BbaClassifier c, BbaBirth::By by, const std::vector<std::uint32_t>& keep);
  std::uint8_t bits_;
  std::uint32_t mask_;
  std::vector<BbaClassifier> rules_;
  BbaParams params_;
  std::vector<BbaMessage> internal_;         ///< the last winners' internal messages
  std::vector<double> last_bid_;             ///< per classifier: its winning bid last tick (0: it did not win)
  std::vector<std::uint32_t> last_external_; ///< who posted the last tick's external messages
  std::vector<Activation> active_;           ///< the last tick's winners (with chaining on)
  std::vector<std::uint32_t> before_;        ///< the winners of the tick before it (0-based)
  std::uint64_t ticks_ = 0;
  double start_total_ = 0.0;
  double payoff_total_ = 0.0, taxes_total_ = 0.0, to_detectors_total_ = 0.0, born_total_ = 0.0, died_total_ = 0.0;
  double shared_total_ = 0.0;
  std::uint64_t births_[4] = {0, 0, 0, 0};
  std::uint64_t deaths_ = 0;
};

} // namespace dqlcs
