//! What the windowed examples (`editor`, `showcase`) share: `--frames N` and `--screenshot
//! FILE.png` for unattended runs (CI runs them under Xvfb), and an orbiting camera.

use std::path::PathBuf;

use bevy::input::mouse::{AccumulatedMouseMotion, AccumulatedMouseScroll};
use bevy::prelude::*;
use bevy::render::view::screenshot::{Screenshot, save_to_disk};
use clap::builder::ArgPredicate;
use clap::{Args, value_parser};

/// An unattended run: after `frames` frames, save a screenshot (if asked) and exit. The
/// windowed examples' `--frames N --screenshot FILE.png` options (`#[command(flatten)]`).
#[derive(Resource, Args, Clone, Debug)]
pub struct AutoExit {
    /// Frames to run, then exit (1 or more; default: until the window closes, 60 with
    /// --screenshot)
    #[arg(
        long,
        value_name = "N",
        value_parser = value_parser!(u32).range(1..),
        default_value_if("screenshot", ArgPredicate::IsPresent, "60"),
    )]
    pub frames: Option<u32>,
    /// Save the window's last frame to this PNG file, then exit
    #[arg(long, value_name = "FILE.png")]
    pub screenshot: Option<PathBuf>,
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
