//! The passes a frame times, and a time for each.

/// The GPU passes a frame times. A frame records them in `Pass::RECORDED`'s
/// order, one timestamp after each: the objects and the sky before the
/// water (the screen-space methods' copy of the opaque scene is timed with
/// the water pass), the analysis last. Reports list them in `Pass::ALL`'s.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Pass {
    Reflection,
    Refraction,
    Waves,
    Water,
    Objects,
    Sky,
    Analysis,
}

impl Pass {
    /// Every pass, in the order reports list them (and `PassTimes` holds them).
    pub const ALL: [Pass; 7] =
        [Pass::Reflection, Pass::Refraction, Pass::Waves, Pass::Water, Pass::Objects, Pass::Sky, Pass::Analysis];

    /// Every pass, in the order a frame records them.
    pub const RECORDED: [Pass; 7] =
        [Pass::Reflection, Pass::Refraction, Pass::Waves, Pass::Objects, Pass::Sky, Pass::Water, Pass::Analysis];

    /// Its name in reports, labels and files.
    pub const fn name(self) -> &'static str {
        match self {
            Pass::Reflection => "reflection",
            Pass::Refraction => "refraction",
            Pass::Waves => "waves",
            Pass::Water => "water",
            Pass::Objects => "objects",
            Pass::Sky => "sky",
            Pass::Analysis => "analysis",
        }
    }

    /// The timestamp written once it is recorded (0 is the frame's start).
    pub(crate) const fn timestamp(self) -> u32 {
        let mut i = 0;
        while Pass::RECORDED[i] as u8 != self as u8 {
            i += 1;
        }
        i as u32 + 1
    }
}

impl std::fmt::Display for Pass {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.pad(self.name())
    }
}

/// A time for each pass, milliseconds.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PassTimes([f64; Pass::ALL.len()]);

impl PassTimes {
    /// Each pass with its time, in `Pass::ALL`'s order.
    pub fn iter(&self) -> impl Iterator<Item = (Pass, f64)> + '_ {
        Pass::ALL.into_iter().map(|p| (p, self[p]))
    }
}

impl std::ops::Index<Pass> for PassTimes {
    type Output = f64;
    fn index(&self, pass: Pass) -> &f64 {
        &self.0[pass as usize]
    }
}

impl std::ops::IndexMut<Pass> for PassTimes {
    fn index_mut(&mut self, pass: Pass) -> &mut f64 {
        &mut self.0[pass as usize]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every pass is recorded once, and each has a timestamp of its own
    /// after the frame's first.
    #[test]
    fn each_pass_is_recorded_once_with_its_own_timestamp() {
        let mut recorded = Pass::RECORDED.to_vec();
        recorded.sort();
        assert_eq!(recorded, Pass::ALL.to_vec());
        let mut stamps: Vec<u32> = Pass::ALL.iter().map(|p| p.timestamp()).collect();
        stamps.sort();
        assert_eq!(stamps, (1..=Pass::ALL.len() as u32).collect::<Vec<_>>());
        assert_eq!(Pass::Water.timestamp(), 6, "the water after the objects and the sky");
    }
}
