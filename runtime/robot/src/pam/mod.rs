//! PAM — perceptual anchoring (control-cycle steps 2 and 6, see ARCHITECTURE.md): the Local Perceptual
//! Space of LPOs, the needs array and camera control.

pub mod camera_control;
pub mod lpo;
pub mod lps;
pub mod needs;

pub use camera_control::{CameraControl, CameraControlConfig, HeadDecision};
pub use lpo::{Lpo, LpoSource, LpoView};
pub use lps::{Lps, LpsConfig};
pub use needs::Needs;
