//! What the screen-space methods' analysis output says (`ssr`, `ssr-dbs`;
//! their rows in `method_table.rs`): per water pixel, whether the march
//! through the main view's depth found an answer.

use waterline::error::{Error, Result};
use waterline::gpu::readback::FloatImage;

/// Of the water pixels of a screen-space method's analysis image, how many
/// the march answered and how many it did not.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SsrCoverage {
    /// Pixels where water shows (the analysis is zero elsewhere).
    pub water: usize,
    /// Of those, where the march found no surface: off screen, past its
    /// steps, or the sky (the method fell back: to the sky for `ssr`, to
    /// DBS for `ssr-dbs`).
    pub misses: usize,
}

impl SsrCoverage {
    /// The share of the water pixels where SSR has no answer; 0 without water.
    pub fn miss_share(&self) -> f64 {
        if self.water == 0 {
            0.0
        } else {
            self.misses as f64 / self.water as f64
        }
    }
}

/// Counts, from a screen-space method's analysis image, the water pixels
/// and those where the march had no answer: the fourth channel is +1 where
/// it hit, -1 where it did not, 0 where no water shows. Any other value
/// means the image is not a screen-space method's: an error naming it.
pub fn coverage(analysis: &FloatImage) -> Result<SsrCoverage> {
    let mut counts = SsrCoverage { water: 0, misses: 0 };
    for (i, t) in analysis.texels.iter().enumerate() {
        let w = t[3];
        if w == 1.0 {
            counts.water += 1;
        } else if w == -1.0 {
            counts.water += 1;
            counts.misses += 1;
        } else if *t != [0.0; 4] {
            let (x, y) = (i as u32 % analysis.width.max(1), i as u32 / analysis.width.max(1));
            return Err(Error::InvalidParameter(format!(
                "{}: texel ({x}, {y}) has {w} in its fourth channel, where a screen-space method's analysis \
                 holds +1 (hit), -1 (no answer) or 0 (no water)",
                analysis.name
            )));
        }
    }
    Ok(counts)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn image(texels: Vec<[f32; 4]>) -> FloatImage {
        FloatImage { name: "analysis".into(), width: texels.len() as u32, height: 1, texels }
    }

    #[test]
    fn counts_hits_misses_and_no_water() {
        let c = coverage(&image(vec![[0.5, 0.5, 3.0, 1.0], [0.2, 0.7, 900.0, -1.0], [0.0; 4], [0.1, 0.1, 2.0, -1.0]]))
            .unwrap();
        assert_eq!(c, SsrCoverage { water: 3, misses: 2 });
        assert!((c.miss_share() - 2.0 / 3.0).abs() < 1e-12);
        assert_eq!(coverage(&image(vec![[0.0; 4]])).unwrap().miss_share(), 0.0);
    }

    #[test]
    fn refuses_another_methods_analysis() {
        // DBS's fourth channel is d at uv0.
        let e = coverage(&image(vec![[0.0; 4], [0.5, 0.5, 3.0, 2.5]])).unwrap_err().to_string();
        assert!(e.contains("texel (1, 0) has 2.5"), "{e}");
    }
}
