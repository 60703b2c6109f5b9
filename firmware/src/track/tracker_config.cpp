#include "footfollow/track/tracker_config.hpp"

#include "footfollow/core/detmath.hpp"

namespace ff::track {

namespace {
bool finitePos(float v) noexcept { return detmath::isFinite(v) && v > 0.0f; }
bool finiteNonNeg(float v) noexcept { return detmath::isFinite(v) && v >= 0.0f; }
}  // namespace

const char* TrackerConfig::firstInvalidField() const noexcept {
  if (method != Method::kHprime && method != Method::kRgb) return "method";
  if (particles_per_foot < 1 || particles_per_foot > cap::kMaxParticles) return "particles_per_foot";
  if (!finiteNonNeg(noise.pos_px) || noise.pos_px > 1000.0f) return "noise.pos_px";
  if (!finiteNonNeg(noise.vel_pxps) || noise.vel_pxps > 10000.0f) return "noise.vel_pxps";
  if (!(noise.jump_fraction >= 0.0f && noise.jump_fraction <= 1.0f)) return "noise.jump_fraction";
  if (!finiteNonNeg(noise.jump_vel_pxps) || noise.jump_vel_pxps > 10000.0f) return "noise.jump_vel_pxps";
  if (!(noise.below_image_px >= 0.0f && noise.below_image_px <= static_cast<float>(cap::kMaxImageHeight_px)))
    return "noise.below_image_px";
  if (!finitePos(noise.max_speed_pxps) || noise.max_speed_pxps > 100000.0f) return "noise.max_speed_pxps";
  if (hprime_smoothing_bins < 0 || hprime_smoothing_bins > cap::kMaxHistSmoothingRadius) return "hprime_smoothing_bins";
  if (rgb_smoothing_levels < 0 || rgb_smoothing_levels >= cap::kRgbLevels) return "rgb_smoothing_levels";
  if (pool_radius_px < 0 || pool_radius_px > cap::kMaxPoolRadius_px) return "pool_radius_px";
  if (!finiteNonNeg(lowest_threshold) || lowest_threshold > 1.0f) return "lowest_threshold";
  if (lowest_support < 1 || lowest_support > cap::kMaxParticles) return "lowest_support";
  if (lowest_window_px < 1 || lowest_window_px > cap::kMaxImageHeight_px) return "lowest_window_px";
  if (!(lowest_threshold_rel >= 0.0f && lowest_threshold_rel <= 1.0f)) return "lowest_threshold_rel";
  if (!(surround_margin >= 0.0f && surround_margin <= 4.0f)) return "surround_margin";
  if (!(exclusion >= 0.0f && exclusion <= 1.0f)) return "exclusion";
  if (!finitePos(exclusion_min_radius_px) || exclusion_min_radius_px > 1000.0f) return "exclusion_min_radius_px";
  if (!finitePos(exclusion_radius_spreads) || exclusion_radius_spreads > 100.0f) return "exclusion_radius_spreads";
  if (!(search_fraction >= 0.0f && search_fraction <= 1.0f)) return "search_fraction";
  if (!finitePos(search_half_width_spreads) || search_half_width_spreads > 100.0f) return "search_half_width_spreads";
  if (!finitePos(search_half_height_spreads) || search_half_height_spreads > 100.0f) return "search_half_height_spreads";
  if (!(recovery_fraction >= 0.0f && recovery_fraction <= 1.0f)) return "recovery_fraction";
  if (!(recovery_confidence >= 0.0f && recovery_confidence <= 1.0f)) return "recovery_confidence";
  if (!(search_min_lux >= 0.0f && search_min_lux <= 100000.0f)) return "search_min_lux";
  if (!(reentry_fraction >= 0.0f && reentry_fraction <= 1.0f)) return "reentry_fraction";
  if (!(reentry_confidence >= 0.0f && reentry_confidence <= 1.0f)) return "reentry_confidence";
  if (reentry_band_px < 1 || reentry_band_px > cap::kMaxImageHeight_px) return "reentry_band_px";
  if (reentry_trigger_px < 1 || reentry_trigger_px > cap::kMaxImageHeight_px) return "reentry_trigger_px";
  if (!(one_foot_ratio >= 0.0f && one_foot_ratio <= 1.0f)) return "one_foot_ratio";
  if (!(one_foot_min_confidence >= 0.0f && one_foot_min_confidence <= 1.0f)) return "one_foot_min_confidence";
  if (!(one_foot_search_fraction >= 0.0f && one_foot_search_fraction <= 1.0f)) return "one_foot_search_fraction";
  if (!(one_foot_merge_fraction >= 0.0f && one_foot_merge_fraction <= 1.0f)) return "one_foot_merge_fraction";
  if (!(one_foot_exclusion >= 0.0f && one_foot_exclusion <= 1.0f)) return "one_foot_exclusion";
  if (acc_bin_px < 1 || acc_bin_px > cap::kMaxImageWidth_px) return "acc_bin_px";
  if (!finitePos(acc_sigma_px) || 4.0f * acc_sigma_px / static_cast<float>(acc_bin_px) >
                                      static_cast<float>(cap::kMaxAccKernelRadius))
    return "acc_sigma_px";
  if (roi_margin_px < pool_radius_px || roi_margin_px > cap::kMaxImageWidth_px) return "roi_margin_px";
  if (!finitePos(max_dt_s) || max_dt_s > 10.0f) return "max_dt_s";
  if (background.frames < 1 || background.frames > cap::kMaxBackgroundFrames) return "background.frames";
  if (!(background.lower_start_fraction >= 0.0f && background.lower_start_fraction < 1.0f))
    return "background.lower_start_fraction";
  if (background.min_diff_luma < 0 || background.min_diff_luma > 255) return "background.min_diff_luma";
  if (!finiteNonNeg(background.noise_k) || background.noise_k > 100.0f) return "background.noise_k";
  if (background.min_area_px < 1) return "background.min_area_px";
  if (!(background.max_area_fraction > 0.0f && background.max_area_fraction <= 1.0f))
    return "background.max_area_fraction";
  if (background.merge_gap_px < 0 || background.merge_gap_px > cap::kMaxImageWidth_px) return "background.merge_gap_px";
  if (!(background.merge_min_fraction >= 0.0f && background.merge_min_fraction <= 1.0f))
    return "background.merge_min_fraction";
  if (!(background.shadow_min_ratio >= 0.0f && background.shadow_min_ratio <= 1.0f)) return "background.shadow_min_ratio";
  if (!(background.shadow_max_ratio >= background.shadow_min_ratio && background.shadow_max_ratio <= 1.0f))
    return "background.shadow_max_ratio";
  if (background.shadow_chroma_tol < 0 || background.shadow_chroma_tol > 255) return "background.shadow_chroma_tol";
  if (!(background.gain_deadband >= 0.0f && background.gain_deadband <= 0.5f)) return "background.gain_deadband";
  if (!(acquire_feet_fraction > 0.0f && acquire_feet_fraction <= 1.0f)) return "acquire_feet_fraction";
  return nullptr;
}

}  // namespace ff::track
