//! What the windowed examples (`editor`, `showcase`) share: `--frames N` and `--screenshot
//! PATH` for unattended runs (CI runs them under Xvfb), and an orbiting camera.

use std::path::PathBuf;

use bevy::input::mouse::{AccumulatedMouseMotion, AccumulatedMouseScroll};
use bevy::prelude::*;
use bevy::render::view::screenshot::{Screenshot, save_to_disk};

/// An unattended run: after `frames` frames, save a screenshot (if asked) and exit.
#[derive(Resource, Clone, Debug, Default)]
pub struct AutoExit {
    /// Frames to run (`None`: run until the window closes).
    pub frames: Option<u32>,
    /// Where to save the primary window's last frame (PNG).
    pub screenshot: Option<PathBuf>,
}

impl AutoExit {
    /// Takes `--frames N` and `--screenshot PATH` out of `args`; `Err` names a bad value.
    pub fn from_args(args: &mut Vec<String>) -> Result<Self, String> {
        let mut out = Self::default();
        let mut i = 0;
        while i < args.len() {
            match args[i].as_str() {
                "--frames" => {
                    let v = args.get(i + 1).ok_or("--frames needs a number")?;
                    let n: u32 = v
                        .parse()
                        .map_err(|_| format!("--frames: `{v}` is not a frame count (1 or more)"))?;
                    if n == 0 {
                        return Err("--frames: 0 frames; give 1 or more".into());
                    }
                    out.frames = Some(n);
                    args.drain(i..i + 2);
                }
                "--screenshot" => {
                    let v = args.get(i + 1).ok_or("--screenshot needs a file path")?;
                    out.screenshot = Some(PathBuf::from(v));
                    args.drain(i..i + 2);
                }
                _ => i += 1,
            }
        }
        if out.screenshot.is_some() && out.frames.is_none() {
            out.frames = Some(60);
        }
        Ok(out)
    }
}

/// Counts frames; at the last one asks for the screenshot, and exits once it is written (or
/// at once without one). Gives up with an error after 60 s of waiting for the file.
pub fn auto_exit(
    auto: Res<AutoExit>,
    mut frame: Local<u32>,
    mut asked: Local<Option<std::time::Instant>>,
    mut commands: Commands,
    mut exit: MessageWriter<AppExit>,
) {
    let Some(frames) = auto.frames else {
        return;
    };
    *frame += 1;
    if *frame < frames {
        return;
    }
    match (&auto.screenshot, *asked) {
        (None, _) => {
            exit.write(AppExit::Success);
        }
        (Some(path), None) => {
            let _ = std::fs::remove_file(path);
            commands
                .spawn(Screenshot::primary_window())
                .observe(save_to_disk(path.clone()));
            *asked = Some(std::time::Instant::now());
        }
        (Some(path), Some(at)) => {
            if std::fs::metadata(path).is_ok_and(|m| m.len() > 0) {
                // The file is written in one go after encoding; one more frame lets it close.
                println!("saved {}", path.display());
                exit.write(AppExit::Success);
            } else if at.elapsed().as_secs() > 60 {
                eprintln!(
                    "the screenshot {} was not written within 60 s",
                    path.display()
                );
                exit.write(AppExit::error());
            }
        }
    }
}

/// A camera that orbits `focus`: drag with the right mouse button, scroll to zoom; with
/// `spin` (rad/s) it turns by itself.
#[derive(Component, Clone, Debug)]
pub struct Orbit {
    /// The point looked at.
    pub focus: Vec3,
    /// Distance to the focus.
    pub distance: f32,
    /// Angle about +Y (rad).
    pub yaw: f32,
    /// Angle above the horizon (rad, kept within ±85°).
    pub pitch: f32,
    /// Turning by itself (rad/s).
    pub spin: f32,
}

impl Orbit {
    /// The camera transform for this orbit.
    pub fn transform(&self) -> Transform {
        let rot = Quat::from_euler(EulerRot::YXZ, self.yaw, -self.pitch, 0.0);
        Transform::from_translation(self.focus + rot * Vec3::new(0.0, 0.0, self.distance))
            .looking_at(self.focus, Vec3::Y)
    }
}

/// Moves [`Orbit`] cameras (right drag, scroll, spin). `blocked` is true while a UI has the
/// pointer.
pub fn orbit(
    time: Res<Time>,
    buttons: Res<ButtonInput<MouseButton>>,
    motion: Res<AccumulatedMouseMotion>,
    scroll: Res<AccumulatedMouseScroll>,
    mut cameras: Query<(&mut Orbit, &mut Transform)>,
) {
    for (mut o, mut t) in &mut cameras {
        o.yaw += o.spin * time.delta_secs();
        if buttons.pressed(MouseButton::Right) {
            o.yaw -= motion.delta.x * 0.005;
            o.pitch = (o.pitch + motion.delta.y * 0.005).clamp(-1.48, 1.48);
        }
        if scroll.delta.y != 0.0 {
            o.distance = (o.distance * (1.0 - 0.1 * scroll.delta.y.signum())).clamp(0.5, 100.0);
        }
        *t = o.transform();
    }
}
