//! The three networks together, as the pipeline runs them.

use crate::extract::{Extractor, ExtractorConfig};
use crate::keyframe::{KeyframeNet, KeyframeNetConfig};
use crate::verify::{Verifier, VerifierConfig};
use crate::weights::{Network, WeightsError, WeightsSource};

/// The three networks of SaLfD.
#[derive(Clone, Debug)]
pub struct Networks {
    /// Stage 1: is a person operating?
    pub keyframe: KeyframeNet,
    /// Stage 2: which brick went where?
    pub extractor: Extractor,
    /// Stage 3: does the twin's render match the observation?
    pub verifier: Verifier,
}

impl Networks {
    /// The networks with weights from `source`.
    pub fn load(source: &WeightsSource) -> Result<Networks, WeightsError> {
        let device = crate::device();
        Ok(Networks {
            keyframe: source.load(Network::Keyframe, KeyframeNetConfig::new().init(&device))?,
            extractor: source.load(Network::Extractor, ExtractorConfig::new().init(&device))?,
            verifier: source.load(Network::Verifier, VerifierConfig::new().init(&device))?,
        })
    }

    /// The networks with freshly initialised (untrained) weights drawn from `seed`: for timing
    /// the pipeline before training, never for results.
    pub fn initial(seed: u64) -> Networks {
        let device = crate::device();
        Networks {
            keyframe: crate::seeded(seed, &device, |d| KeyframeNetConfig::new().init(d)),
            extractor: crate::seeded(seed + 1, &device, |d| ExtractorConfig::new().init(d)),
            verifier: crate::seeded(seed + 2, &device, |d| VerifierConfig::new().init(d)),
        }
    }
}
