//! How a plan is learned: the method and everything that tunes it.

use vision::sliding::SlidingFilter;

use crate::change::ChangeOptions;

/// How a plan is learned.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Method {
    /// Keyframes, candidates and simulation verification (the paper's method).
    Salfd,
    /// Keyframes and the top-ranked candidate, without verification (the paper's ablation).
    Lfd,
    /// The authors' earlier rule-based method on colour images.
    Baseline,
}

impl Method {
    /// Every method, in the order of the paper's Table I.
    pub const ALL: [Method; 3] = [Method::Baseline, Method::Lfd, Method::Salfd];

    /// The method's name on the command line and in tables.
    pub const fn name(self) -> &'static str {
        match self {
            Method::Salfd => "salfd",
            Method::Lfd => "lfd",
            Method::Baseline => "baseline",
        }
    }

    /// The method called `name`.
    pub fn from_name(name: &str) -> Option<Method> {
        Method::ALL.into_iter().find(|m| m.name() == name)
    }

    /// Whether the method runs the networks.
    pub const fn uses_networks(self) -> bool {
        !matches!(self, Method::Baseline)
    }
}

/// The default verification threshold δ_s. High, so that the rule is close to taking the
/// best-scoring candidate: at 0.5 the first candidate above it is often a near miss ranked before
/// the truth (a 1x6 one stud off where a 1x8 went).
pub const DELTA_S: f32 = 0.95;

/// Which judge finds a recording's keyframes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum KeyframeJudge {
    /// The method's own: the keyframe network for LfD and SaLfD, frame differencing for the
    /// baseline.
    #[default]
    Method,
    /// Frame differencing (the baseline's change judge) for every method: what the keyframe
    /// network buys, in an ablation.
    Differencing,
}

/// Everything that tunes learning.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LearnOptions {
    /// The method.
    pub method: Method,
    /// Verification accepts the first candidate whose similarity exceeds this.
    pub delta_s: f32,
    /// The sliding filter turning per-frame judgements into keyframes.
    pub filter: SlidingFilter,
    /// How changes between keyframes are found.
    pub change: ChangeOptions,
    /// Which judge finds the keyframes.
    pub keyframes: KeyframeJudge,
    /// The rules a step applies beside what the networks, or the baseline's box, read.
    pub rules: Rules,
}

/// The rules a step of the networks' methods applies beside the networks (the colour from the
/// top the baseline's too), each of which an ablation switches off to show what it buys
/// ([`Rules::ALL`]: every one, the default).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Rules {
    /// Every brick resting where the depth rose is a candidate too (off: the extractor's
    /// ranked candidates alone).
    pub depth_candidates: bool,
    /// The window's calibration is registered against the twin's render of the plan so far
    /// (off: the depth is read through the plate-wide registration alone).
    pub window_registration: bool,
    /// The brick taken duels its rivals in shape on the observed depth (SaLfD; off: the
    /// verifier's choice stands).
    pub duels: bool,
    /// The brick taken gets the colour its top shows against the twin's render (SaLfD and the
    /// baseline; off: the verifier's colour stands, and the baseline's lit colour).
    pub colour_from_top: bool,
    /// That colour is read under the room's light as the bricks read so far show it (off:
    /// under the first keyframe's light).
    pub room_light: bool,
}

impl Rules {
    /// Every rule on.
    pub const ALL: Rules = Rules {
        depth_candidates: true,
        window_registration: true,
        duels: true,
        colour_from_top: true,
        room_light: true,
    };
}

impl Default for Rules {
    fn default() -> Rules {
        Rules::ALL
    }
}

impl LearnOptions {
    /// The defaults for `method`: δ_s = [`DELTA_S`], the default sliding filter and change
    /// detection, the method's own keyframe judge, every rule.
    pub fn new(method: Method) -> LearnOptions {
        LearnOptions {
            method,
            delta_s: DELTA_S,
            filter: SlidingFilter::default(),
            change: ChangeOptions::default(),
            keyframes: KeyframeJudge::Method,
            rules: Rules::ALL,
        }
    }
}
