//! Saving and loading the networks' weights as safetensors files.
//!
//! A weights directory holds one file per network ([`Network::file_name`]). The binary embeds the
//! files found in the workspace's `assets/weights/` at build time (see `build.rs`) as the default;
//! a directory given at run time replaces them. A file that is not safetensors, or whose tensors
//! do not fit the network (a missing, extra or differently shaped tensor), is refused with an
//! error naming the file and the tensors.

use std::fmt;
use std::path::{Path, PathBuf};

use burn::module::Module;
use burn::store::{ModuleSnapshot, SafetensorsStore};

/// The three networks, as far as their weight files go.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Network {
    /// [`crate::KeyframeNet`].
    Keyframe,
    /// [`crate::Extractor`].
    Extractor,
    /// [`crate::Verifier`].
    Verifier,
}

impl Network {
    /// All three, in pipeline order.
    pub const ALL: [Network; 3] = [Network::Keyframe, Network::Extractor, Network::Verifier];

    /// The network's file in a weights directory.
    pub const fn file_name(self) -> &'static str {
        match self {
            Network::Keyframe => "keyframe.safetensors",
            Network::Extractor => "extractor.safetensors",
            Network::Verifier => "verifier.safetensors",
        }
    }

    /// The weights embedded in the binary, when `assets/weights/` held this network's file at
    /// build time.
    pub fn embedded(self) -> Option<&'static [u8]> {
        match self {
            Network::Keyframe => embedded::KEYFRAME,
            Network::Extractor => embedded::EXTRACTOR,
            Network::Verifier => embedded::VERIFIER,
        }
    }
}

mod embedded {
    include!(concat!(env!("OUT_DIR"), "/embedded_weights.rs"));
}

/// Where to read weights from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum WeightsSource {
    /// The files embedded in the binary.
    Embedded,
    /// A directory with one file per network.
    Dir(PathBuf),
}

impl WeightsSource {
    /// `network`'s weights loaded into `module` (a freshly initialised network of the right
    /// configuration).
    pub fn load<M: Module>(&self, network: Network, module: M) -> Result<M, WeightsError> {
        match self {
            WeightsSource::Embedded => {
                let bytes = network
                    .embedded()
                    .ok_or(WeightsError::NotEmbedded(network))?;
                apply(
                    module,
                    bytes.to_vec(),
                    &format!("embedded {}", network.file_name()),
                )
            }
            WeightsSource::Dir(dir) => {
                let path = dir.join(network.file_name());
                let bytes = std::fs::read(&path).map_err(|source| WeightsError::Io {
                    path: path.clone(),
                    source,
                })?;
                apply(module, bytes, &path.display().to_string())
            }
        }
    }
}

/// Why weights could not be saved or loaded.
#[derive(Debug)]
pub enum WeightsError {
    /// A file could not be read or written.
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        source: std::io::Error,
    },
    /// The bytes are not a safetensors file.
    Format {
        /// The file (or "embedded …").
        origin: String,
        /// What the safetensors reader said.
        message: String,
    },
    /// The file's tensors do not fit the network.
    Mismatch {
        /// The file (or "embedded …").
        origin: String,
        /// Tensors the network has and the file lacks.
        missing: Vec<String>,
        /// Tensors the file has and the network lacks.
        unused: Vec<String>,
        /// Tensors of the wrong shape or type.
        wrong: Vec<String>,
    },
    /// The binary was built without this network's weights.
    NotEmbedded(Network),
}

impl fmt::Display for WeightsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            WeightsError::Io { path, source } => write!(f, "{}: {source}", path.display()),
            WeightsError::Format { origin, message } => {
                write!(f, "{origin}: not a readable safetensors file: {message}")
            }
            WeightsError::Mismatch {
                origin,
                missing,
                unused,
                wrong,
            } => {
                write!(f, "{origin}: the tensors do not fit the network:")?;
                for (what, names) in [
                    ("missing", missing),
                    ("not in the network", unused),
                    ("wrong shape or type", wrong),
                ] {
                    if !names.is_empty() {
                        write!(f, " {what}: {};", names.join(", "))?;
                    }
                }
                Ok(())
            }
            WeightsError::NotEmbedded(network) => write!(
                f,
                "this binary was built without {} in assets/weights/: pass a weights directory",
                network.file_name()
            ),
        }
    }
}

/// The system's reason of an I/O error is part of the message, not a separate cause, so that it
/// prints once.
impl std::error::Error for WeightsError {}

/// Writes `module`'s weights to `dir/network.file_name()` (through a temporary file in the same
/// directory, so that a failure never leaves a half-written file) and returns the path.
pub fn save<M: Module>(module: &M, network: Network, dir: &Path) -> Result<PathBuf, WeightsError> {
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| WeightsError::Io { path, source }
    };
    std::fs::create_dir_all(dir).map_err(io(dir))?;
    let path = dir.join(network.file_name());
    let mut store = SafetensorsStore::from_bytes(None).metadata("network", network.file_name());
    module
        .save_into(&mut store)
        .map_err(|e| format_error(&path, e))?;
    let bytes = store.get_bytes().map_err(|e| format_error(&path, e))?;
    let temporary = dir.join(format!(".{}.partial", network.file_name()));
    std::fs::write(&temporary, bytes).map_err(io(&temporary))?;
    std::fs::rename(&temporary, &path).map_err(io(&path))?;
    Ok(path)
}

fn format_error(path: &Path, error: impl fmt::Display) -> WeightsError {
    WeightsError::Format {
        origin: path.display().to_string(),
        message: error.to_string(),
    }
}

/// Loads safetensors `bytes` into `module`, refusing any file whose tensors do not match it
/// exactly.
fn apply<M: Module>(mut module: M, bytes: Vec<u8>, origin: &str) -> Result<M, WeightsError> {
    let mut store = SafetensorsStore::from_bytes(Some(bytes))
        .allow_partial(true)
        .validate(false);
    let result = module
        .load_from(&mut store)
        .map_err(|e| WeightsError::Format {
            origin: origin.to_string(),
            message: e.to_string(),
        })?;
    if result.missing.is_empty() && result.unused.is_empty() && result.errors.is_empty() {
        Ok(module)
    } else {
        Err(WeightsError::Mismatch {
            origin: origin.to_string(),
            missing: result.missing.into_iter().map(|(path, _)| path).collect(),
            unused: result.unused,
            wrong: result.errors.iter().map(|e| format!("{e:?}")).collect(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::training::samples::{FRAME_SHAPE, stack};
    use crate::{KeyframeNet, KeyframeNetConfig};

    fn outputs(net: &KeyframeNet) -> Vec<f32> {
        let n: usize = FRAME_SHAPE.iter().product();
        let ramp: Vec<f32> = (0..n).map(|i| i as f32 / n as f32).collect();
        let frames = stack([ramp.as_slice()].into_iter(), FRAME_SHAPE, &crate::device());
        net.probability(frames)
            .into_data()
            .try_into_vec::<f32>()
            .unwrap()
    }

    #[test]
    fn saved_weights_load_back_to_the_same_network() {
        let dir = tempfile::tempdir().unwrap();
        let device = crate::device();
        let trained = crate::seeded(3, &device, |d| KeyframeNetConfig::new().init(d));
        let path = save(&trained, Network::Keyframe, dir.path()).unwrap();
        assert_eq!(path, dir.path().join("keyframe.safetensors"));
        let fresh = crate::seeded(4, &device, |d| KeyframeNetConfig::new().init(d));
        assert_ne!(outputs(&fresh), outputs(&trained));
        let source = WeightsSource::Dir(dir.path().to_path_buf());
        let loaded = source.load(Network::Keyframe, fresh).unwrap();
        assert_eq!(outputs(&loaded), outputs(&trained));
    }

    #[test]
    fn a_corrupt_file_is_refused_naming_it() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join(Network::Keyframe.file_name());
        std::fs::write(&path, b"\x10\x00\x00\x00\x00\x00\x00\x00{not json at all").unwrap();
        let net = crate::seeded(0, &crate::device(), |d| KeyframeNetConfig::new().init(d));
        let error = WeightsSource::Dir(dir.path().to_path_buf())
            .load(Network::Keyframe, net)
            .unwrap_err();
        assert!(matches!(error, WeightsError::Format { .. }), "{error:?}");
        let message = error.to_string();
        assert!(message.contains(&path.display().to_string()), "{message}");
        assert!(
            message.contains("not a readable safetensors file"),
            "{message}"
        );
    }

    #[test]
    fn weights_of_another_shape_are_refused_naming_the_tensors() {
        let dir = tempfile::tempdir().unwrap();
        let device = crate::device();
        let wider = crate::seeded(0, &device, |d| {
            KeyframeNetConfig::new().with_hidden([128, 32]).init(d)
        });
        save(&wider, Network::Keyframe, dir.path()).unwrap();
        let error = WeightsSource::Dir(dir.path().to_path_buf())
            .load(
                Network::Keyframe,
                crate::seeded(0, &device, |d| KeyframeNetConfig::new().init(d)),
            )
            .unwrap_err();
        let WeightsError::Mismatch { wrong, .. } = &error else {
            panic!("expected a mismatch, got {error:?}");
        };
        assert!(!wrong.is_empty());
        let message = error.to_string();
        assert!(message.contains("head.layers.0.weight"), "{message}");
        assert!(message.contains("keyframe.safetensors"), "{message}");
    }

    #[test]
    fn another_networks_file_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        let device = crate::device();
        let verifier = crate::seeded(0, &device, |d| crate::VerifierConfig::new().init(d));
        let written = save(&verifier, Network::Verifier, dir.path()).unwrap();
        std::fs::rename(written, dir.path().join(Network::Keyframe.file_name())).unwrap();
        let error = WeightsSource::Dir(dir.path().to_path_buf())
            .load(
                Network::Keyframe,
                crate::seeded(0, &device, |d| KeyframeNetConfig::new().init(d)),
            )
            .unwrap_err();
        assert!(matches!(error, WeightsError::Mismatch { .. }), "{error}");
    }

    #[test]
    fn a_missing_file_names_its_path() {
        let dir = tempfile::tempdir().unwrap();
        let error = WeightsSource::Dir(dir.path().join("nowhere"))
            .load(
                Network::Verifier,
                crate::seeded(0, &crate::device(), |d| {
                    crate::VerifierConfig::new().init(d)
                }),
            )
            .unwrap_err();
        assert!(matches!(error, WeightsError::Io { .. }));
        assert!(
            error.to_string().contains("nowhere/verifier.safetensors"),
            "{error}"
        );
    }
}
