#pragma once

#include <bitset>
#include <cstddef>
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

namespace visual_collision_learning {

/// What a KeyedJoin does with a record once it holds every part.
enum class JoinRetention {
  kRelease,  ///< report it, then forget it: parts that belong together once (a body and its step, by command id)
  kKeep,     ///< report it and keep it for lookups and waiters until evicted (a frame's parts, by stamp)
};

/// Joins messages that belong together by a key (a command id, a stamp in ns) and arrive in any order, in
/// bounded memory. Header-only and ROS-free: the parts are any copyable types, messages by shared pointer.
///
/// A record holds at most one value per part. put<I>(key, part) stores part I of `key`'s record, creating the
/// record; the first time a record holds every part it is *reported* to the on_complete callback (then dropped
/// under kRelease). whenPresent<I...>(key, waiter) runs `waiter` as soon as the record holds parts I... — at once
/// if it does already — so that a consumer needing only some parts, or one key of several (the two frames of a
/// match), waits without a queue of its own. Under kRelease a put for a key already reported starts a new record.
///
/// Memory is bounded by `capacity` records: beyond it the record with the *smallest* key is evicted (stamps and
/// command ids grow with time, so it is the oldest, also when parts arrive out of order), with its waiters.
/// The counters say what was lost: evicted() records evicted with some but not all parts (and parts put for a key
/// too old to hold), droppedWaiters() waiters that never ran, duplicates() parts put twice for one key (the later
/// replaces the earlier; a record is reported once).
///
/// Callbacks get a copy of the record (cheap for shared pointers) and may call put() and whenPresent() on the same
/// join. Not thread-safe: the caller locks.
template <typename Key, typename... Parts>
class KeyedJoin {
 public:
  static constexpr std::size_t kParts = sizeof...(Parts);
  static_assert(kParts >= 1, "KeyedJoin needs at least one part");
  template <std::size_t I>
  using Part = std::tuple_element_t<I, std::tuple<Parts...>>;

  /// The parts of one key held so far.
  class Record {
   public:
    template <std::size_t I>
    bool has() const { return std::get<I>(parts_).has_value(); }
    /// @throws std::logic_error when part I is absent.
    template <std::size_t I>
    const Part<I>& get() const {
      if (!has<I>()) throw std::logic_error("KeyedJoin::Record::get: part " + std::to_string(I) + " is absent");
      return *std::get<I>(parts_);
    }
    bool complete() const { return present_.all(); }

   private:
    friend class KeyedJoin;
    std::tuple<std::optional<Parts>...> parts_;
    std::bitset<kParts> present_;
  };
  using Callback = std::function<void(const Key&, const Record&)>;

  /// @param capacity records held at most, >= 1. @throws std::invalid_argument when 0.
  KeyedJoin(std::size_t capacity, JoinRetention retention, Callback on_complete = Callback())
      : capacity_(capacity), retention_(retention), on_complete_(std::move(on_complete)) {
    if (capacity_ == 0) throw std::invalid_argument("KeyedJoin: capacity must be >= 1");
  }

  /// Stores part I of `key`'s record; reports the record if this completes it, and runs the waiters it satisfies.
  template <std::size_t I>
  void put(const Key& key, Part<I> part) {
    static_assert(I < kParts, "KeyedJoin::put: no such part");
    auto it = insert(key);
    if (it == entries_.end()) {  // the key is older than everything held: the part is lost at once
      ++evicted_;
      return;
    }
    Record& record = it->second.record;
    if (record.present_.test(I)) ++duplicates_;
    const bool was_complete = record.complete();
    std::get<I>(record.parts_) = std::move(part);
    record.present_.set(I);
    const bool report = !was_complete && record.complete();
    std::vector<Waiter>& waiting = it->second.waiters;
    if (!report && waiting.empty()) return;
    // Run the satisfied waiters, and the report, on a copy: the callbacks may change the map.
    std::vector<Callback> ready;
    for (auto w = waiting.begin(); w != waiting.end();) {
      if ((w->needs & ~record.present_).none()) {
        ready.push_back(std::move(w->callback));
        w = waiting.erase(w);
      } else {
        ++w;
      }
    }
    const Record snapshot = record;
    if (report) {
      ++completed_;
      if (retention_ == JoinRetention::kRelease) {
        dropped_waiters_ += it->second.waiters.size();
        entries_.erase(it);
      }
    }
    if (report && on_complete_) on_complete_(key, snapshot);
    for (Callback& c : ready) c(key, snapshot);
  }

  /// Runs `waiter` once `key`'s record holds parts I... (now, if it does). A waiter for a key not held yet
  /// creates its record (which may be evicted at once if its key is older than everything held).
  template <std::size_t... I>
  void whenPresent(const Key& key, Callback waiter) {
    static_assert(sizeof...(I) >= 1, "KeyedJoin::whenPresent: name the parts to wait for (or use whenComplete)");
    std::bitset<kParts> needs;
    (needs.set(I), ...);
    wait(key, needs, std::move(waiter));
  }
  /// Runs `waiter` once `key`'s record holds every part.
  void whenComplete(const Key& key, Callback waiter) { wait(key, std::bitset<kParts>().set(), std::move(waiter)); }

  /// The record of `key`, nullptr if none is held.
  const Record* find(const Key& key) const {
    auto it = entries_.find(key);
    return it == entries_.end() ? nullptr : &it->second.record;
  }

  std::size_t size() const { return entries_.size(); }
  std::size_t capacity() const { return capacity_; }
  std::size_t completed() const { return completed_; }          ///< records that came to hold every part
  std::size_t evicted() const { return evicted_; }              ///< records (or parts) lost before completing
  std::size_t droppedWaiters() const { return dropped_waiters_; }  ///< waiters evicted (or released) unrun
  std::size_t duplicates() const { return duplicates_; }        ///< parts put twice for one key

 private:
  struct Waiter {
    std::bitset<kParts> needs;
    Callback callback;
  };
  struct Entry {
    Record record;
    std::vector<Waiter> waiters;
  };
  using Map = std::map<Key, Entry>;

  void wait(const Key& key, const std::bitset<kParts>& needs, Callback waiter) {
    auto it = entries_.find(key);
    if (it != entries_.end() && (needs & ~it->second.record.present_).none()) {
      const Record snapshot = it->second.record;
      waiter(key, snapshot);
      return;
    }
    it = insert(key);
    if (it == entries_.end()) {
      ++dropped_waiters_;
      return;
    }
    it->second.waiters.push_back({needs, std::move(waiter)});
  }

  /// The entry of `key`, created if absent; end() when creating it evicted it at once.
  typename Map::iterator insert(const Key& key) {
    auto found = entries_.find(key);
    if (found != entries_.end()) return found;
    entries_.emplace(key, Entry());
    bool self_evicted = false;
    while (entries_.size() > capacity_) {
      auto oldest = entries_.begin();
      self_evicted = self_evicted || !(oldest->first < key || key < oldest->first);
      const std::bitset<kParts>& present = oldest->second.record.present_;
      if (present.any() && !present.all()) ++evicted_;
      dropped_waiters_ += oldest->second.waiters.size();
      entries_.erase(oldest);
    }
    return self_evicted ? entries_.end() : entries_.find(key);
  }

  std::size_t capacity_;
  JoinRetention retention_;
  Callback on_complete_;
  Map entries_;
  std::size_t completed_ = 0, evicted_ = 0, dropped_waiters_ = 0, duplicates_ = 0;
};

}  // namespace visual_collision_learning
