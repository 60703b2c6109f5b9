#pragma once
// The feet tracker's parameters (TrackerConfig, its MotionNoise and BackgroundConfig), declared
// once: key leaf, unit, range, doc (footfollow/core/param.hpp). Defaults are the member
// initialisers of the structs. The ranges keep every value alone inside firstInvalidField();
// the relations it also checks (acc_sigma_px vs acc_bin_px, shadow_max vs shadow_min) are the
// config loader's cross-checks. Pure, constexpr. Thread: any.
#include "footfollow/core/capacity.hpp"
#include "footfollow/core/param.hpp"
#include "footfollow/track/tracker_config.hpp"

namespace ff::track {

template <class V>
constexpr void visitParams(MotionNoise& c, V&& v) {
  using param::Spec;
  v(c.pos_px, Spec{"pos_px", "px", 0, 1000, "std of the position jitter added per step"});
  v(c.vel_pxps, Spec{"vel_pxps", "px/s", 0, 10000, "std of the velocity jitter added per step"});
  v(c.max_speed_pxps, Spec{"max_speed_pxps", "px/s", 1, 100000, "|vx|, |vy| clamp"});
  v(c.jump_fraction, Spec{"jump_fraction", "", 0, 1, "fraction of particles drawing the wide (swing) velocity jitter"});
  v(c.jump_vel_pxps, Spec{"jump_vel_pxps", "px/s", 0, 10000, "std of the jump velocity jitter"});
  v(c.below_image_px, Spec{"below_image_px", "px", 0, cap::kMaxImageHeight_px, "particles may move this far below the image (0: clamped)"});
}

template <class V>
constexpr void visitParams(BackgroundConfig& c, V&& v) {
  using param::Spec;
  v(c.frames, Spec{"frames", "frames", 1, cap::kMaxBackgroundFrames, "frames averaged into the background"});
  v(c.lower_start_fraction, Spec{"lower_start_fraction", "", 0, 0.95, "search rows y >= this x height"});
  v(c.min_diff_luma, Spec{"min_diff_luma", "levels", 0, 255, "foreground threshold floor (luma)"});
  v(c.noise_k, Spec{"noise_k", "sigma", 0, 100, "foreground threshold in noise standard deviations"});
  v(c.min_area_px, Spec{"min_area_px", "px", 1, static_cast<double>(cap::kMaxPixels), "smaller region: too small"});
  v(c.max_area_fraction, Spec{"max_area_fraction", "", 0.01, 1, "larger fraction of the searched area: too large"});
  v(c.merge_gap_px, Spec{"merge_gap_px", "px", 0, cap::kMaxImageWidth_px, "components this near the largest merge into it"});
  v(c.merge_min_fraction, Spec{"merge_min_fraction", "", 0, 1, "... if at least this fraction of its area"});
  v(c.shadow_reject, Spec{"shadow_reject", "", 0, 1, "drop cast shadows from the foreground"});
  v(c.shadow_min_ratio, Spec{"shadow_min_ratio", "", 0, 0.95, "shadow luma ratio lower bound (<= shadow_max_ratio)"});
  v(c.shadow_max_ratio, Spec{"shadow_max_ratio", "", 0.35, 1, "shadow luma ratio upper bound (>= shadow_min_ratio)"});
  v(c.shadow_chroma_tol, Spec{"shadow_chroma_tol", "levels", 0, 255, "shadow chroma tolerance"});
  v(c.gain_compensation, Spec{"gain_compensation", "", 0, 1, "scale the background by the frame's global gain (light changes)"});
  v(c.gain_deadband, Spec{"gain_deadband", "", 0, 0.5, "a global gain within 1 +- this counts as 1"});
}

template <class V>
constexpr void visitParams(TrackerConfig& c, V&& v) {
  using param::Spec;
  v(c.method, Spec{"feature", "", 0, 0, "colour feature: H' (the paper's invariant) or the RGB baseline", 1.0, "hprime|rgb"});
  v(c.particles_per_foot, Spec{"particles_per_foot", "", 1, cap::kMaxParticles, "particles per foot filter (paper: 1200)"});
  v(c.seed, Spec{"seed", "", 0, 4294967295.0, "tracker RNG seed (each filter derives its stream)"});
  visitParams(c.noise, param::InGroup{v, "noise"});
  v(c.hprime_smoothing_bins, Spec{"hprime_smoothing_bins", "bins", 0, cap::kMaxHistSmoothingRadius, "H' histogram smoothing radius"});
  v(c.rgb_smoothing_levels, Spec{"rgb_smoothing_levels", "levels", 0, cap::kRgbLevels - 1, "RGB histogram smoothing radius"});
  v(c.pool_radius_px, Spec{"pool_radius_px", "px", 0, cap::kMaxPoolRadius_px, "likelihood pooling window (2r+1)^2"});
  v(c.lowest_threshold, Spec{"lowest_threshold", "", 0, 1, "likelihood threshold for the lowest point (paper: 1e-5)"});
  v(c.lowest_support, Spec{"lowest_support", "particles", 1, cap::kMaxParticles, "lowest point: at least this many qualifying particles"});
  v(c.lowest_window_px, Spec{"lowest_window_px", "px", 1, cap::kMaxImageHeight_px, "... within this many rows"});
  v(c.lowest_threshold_rel, Spec{"lowest_threshold_rel", "", 0, 1, "... at least this fraction of the model's self-likelihood"});
  v(c.background_weighting, Spec{"background_weighting", "", 0, 1, "weight the colour model against its surround (off: the paper)"});
  v(c.surround_margin, Spec{"surround_margin", "", 0, 4, "surround = learn box grown by this fraction per side"});
  v(c.exclusion, Spec{"exclusion", "", 0, 1, "mutual exclusion of the two filters (0: independent, the paper)"});
  v(c.exclusion_radius_spreads, Spec{"exclusion_radius_spreads", "spreads", 0.1, 100, "exclusion radius in the other cloud's spreads"});
  v(c.exclusion_min_radius_px, Spec{"exclusion_min_radius_px", "px", 0.5, 1000, "exclusion radius floor"});
  v(c.search_fraction, Spec{"search_fraction", "", 0, 1, "fraction of particles searching beside the other foot"});
  v(c.search_half_width_spreads, Spec{"search_half_width_spreads", "spreads", 0.1, 100, "search band half width (other's x spreads)"});
  v(c.search_half_height_spreads, Spec{"search_half_height_spreads", "spreads", 0.1, 100, "search band half height (its y spreads)"});
  v(c.recovery_fraction, Spec{"recovery_fraction", "", 0, 1, "particles re-drawn over the frame when unsure (0: off, the paper)"});
  v(c.recovery_confidence, Spec{"recovery_confidence", "", 0, 1, "recovery below this filter confidence"});
  v(c.search_min_lux, Spec{"search_min_lux", "lx", 0, 100000, "recovery and re-entry only while the light reading is at least this (0: at any light)"});
  v(c.reentry_fraction, Spec{"reentry_fraction", "", 0, 1, "particles re-drawn in the bottom rows after the feet left there (0: off)"});
  v(c.reentry_confidence, Spec{"reentry_confidence", "", 0, 1, "re-entry: feet at least this confident set the trigger; filters below it re-draw"});
  v(c.reentry_band_px, Spec{"reentry_band_px", "px", 1, cap::kMaxImageHeight_px, "re-entry: the bottom rows where it re-draws"});
  v(c.reentry_trigger_px, Spec{"reentry_trigger_px", "px", 1, cap::kMaxImageHeight_px, "re-entry: a confident lowest point in these bottom rows sets it"});
  v(c.one_foot_ratio, Spec{"one_foot_ratio", "", 0, 1, "a foot below this x the other's confidence is hidden (0: off)"});
  v(c.one_foot_min_confidence, Spec{"one_foot_min_confidence", "", 0, 1, "... while the other's is at least this"});
  v(c.one_foot_search_fraction, Spec{"one_foot_search_fraction", "", 0, 1, "hidden filter's particles re-drawn where it should re-appear"});
  v(c.one_foot_merge_fraction, Spec{"one_foot_merge_fraction", "", 0, 1, "centroids closer than this x the last separation: one foot"});
  v(c.one_foot_exclusion, Spec{"one_foot_exclusion", "", 0, 1, "exclusion of the hidden filter from the visible cloud"});
  v(c.acc_bin_px, Spec{"acc_bin_px", "px", 1, cap::kMaxImageWidth_px, "Acc(x) bin width"});
  v(c.acc_sigma_px, Spec{"acc_sigma_px", "px", 0.5, 64, "Acc(x) Gaussian sigma (4 sigma / acc_bin_px <= 128)"});
  v(c.roi_margin_px, Spec{"roi_margin_px", "px", cap::kMaxPoolRadius_px, cap::kMaxImageWidth_px, "feature ROI margin around the particles"});
  v(c.max_dt_s, Spec{"max_dt_s", "s", 0.01, 10, "step() rejects a longer frame gap"});
  visitParams(c.background, param::InGroup{v, "background"});
  v(c.acquire_feet_fraction, Spec{"acquire_feet_fraction", "", 0.05, 1, "acquire learns from the bottom part of the region"});
}

}  // namespace ff::track
