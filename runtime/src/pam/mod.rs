//! PAM — perceptual anchoring (SPEC §3 steps 2 and 6): the Local Perceptual
//! Space of LPOs, the needs array and camera control.

pub mod camera_control;
pub mod lpo;
pub mod lps;
pub mod needs;

pub use camera_control::{CameraControl, CameraControlConfig, HeadDecision};
pub use lpo::{Lpo, LpoSource, LpoView};
pub use lps::{Lps, LpsConfig};
pub use needs::Needs;
