#pragma once
// The navigation estimates at every filter time (`replay --every-sample`, navigation_samples.csv):
// the forward estimate of each record, and the exact RTS estimate there. The grid smoother
// (replay/grid_smoother.hpp) gives the smoothed estimate on the grid only; between two grid
// steps this class runs rts_step (jaia_aie/rts_smoother.hpp) backwards over the forward records
// of the interval, from the grid smoother's estimate at the interval's end. So the rows at the
// grid times are estimates.csv's, and every other row is one RTS step from the next.
//
// A forward record is plain fixed-size data (trivially copyable); the filter itself is not
// (its Eigen members), so the records are spilled rather than a filter snapshot re-run, packed
// to what rts_step reads, with that time's sensor updates (1.9 kB of temporary file per filter
// time with its row: 1,432 + 472 bytes), two chunks of them in memory, and no second forward
// pass.
#include <cstddef>
#include <cstdint>
#include <functional>

#include "jaia_aie/navigation_filter.hpp"
#include "jaia_aie/navigation_model.hpp"  // kNavTransitionPattern
#include "jaia_aie/rts_smoother.hpp"
#include "replay/navigation_track.hpp"
#include "replay/packed_symmetric.hpp"
#include "replay/spill_array.hpp"

namespace jaia_aie {

class NavigationSamples {
 public:
  using Filter = NavigationFilter<double>;
  /// The estimate's point (NavigationTrack's conversion: degrees, 1σ, lat/lon).
  using ToPoint = std::function<NavigationPoint(const Filter::Vector&, const Filter::Matrix&,
                                                const BiasSensitivity&)>;

  NavigationSamples(std::size_t chunk, ToPoint point);

  /// Each forward record, in time order, as given to GridSmoother::add: `status`, the bits its
  /// prediction and updates raised; `k`, its grid step or -1; `j`, the filter's bias sensitivity
  /// there (the smoothed row uses it too, as the grid's does).
  void add(const Filter::Record& record, Status status, std::int64_t k, const BiasSensitivity& j);
  /// A sensor's update (fused or rejected) at the filter's current time, before that time's
  /// add(): its innovation, σ, NIS and gate, the angles' scaled by `scale` (to degrees). The
  /// last update of a sensor at one time is the one kept.
  void note_update(const Filter& filter, NavigationSensor sensor, double scale);

  /// In the grid smoother's backward pass, for each grid step k from the last to the first,
  /// with its smoothed estimate: the row of k, then the rows of the records before it back to
  /// the previous grid step's (exclusive; before the first grid step, back to the first record).
  void smooth_back_from(std::int64_t k, const Filter::Vector& x, const Filter::Matrix& P,
                        Status status);

  static constexpr int kStates = Filter::kStates;
  static constexpr int kTriangle = kPackedSymmetricSize<kStates>;
  /// A forward record as rts_step reads it, packed without loss: the covariances' lower
  /// triangles (the filter symmetrises both exactly) and the transition's entries of
  /// kNavTransitionPattern (every other entry is the identity's): 1.2 kB against 3.1 kB,
  /// and 240 bytes of the time's updates.
  struct Entry {
    double time;
    double predicted[kStates], filtered[kStates];
    double predicted_covariance[kTriangle], filtered_covariance[kTriangle];
    double transition[detail::kNavTransitionPatternSize];
    Status status;
    std::int64_t k;
    NavigationUpdates updates;
    BiasSensitivity bias_sensitivity;
  };
  static Entry pack(const Filter::Record& record, Status status, std::int64_t k);
  static Filter::Record unpack(const Entry& entry);

  std::int64_t rows() const { return rows_.size(); }
  /// Row i in time order (0 <= i < rows()).
  NavigationSampleRow row(std::int64_t i) { return rows_[rows_.size() - 1 - i]; }

 private:
  void push_row(const Entry& entry, const Filter::Record& record, const NavigationPoint& smooth);

  static NavigationUpdates no_updates();

  ToPoint point_;
  NavigationUpdates pending_ = no_updates();  ///< the updates at the filter's current time
  SpillArray<Entry> records_;
  SpillArray<NavigationSampleRow> rows_;  ///< in reverse time order
  std::int64_t cursor_ = -1;              ///< the next record back
  bool backward_ = false;
};

}  // namespace jaia_aie
