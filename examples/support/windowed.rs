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

/// Runs [`AutoExit`]: inserts it, and counts its frames only once the renderer has no
/// pipeline left to compile, so `--frames N` means N frames of the finished picture whatever
/// the machine's speed (pipelines compile off the frame in a windowed app).
pub struct AutoExitPlugin(pub AutoExit);

impl Plugin for AutoExitPlugin {
    fn build(&self, app: &mut App) {
        let waiting = PipelinesWaiting::default();
        app.insert_resource(self.0.clone())
            .insert_resource(waiting.clone())
            .add_systems(Update, auto_exit);
        app.sub_app_mut(bevy::render::RenderApp)
            .insert_resource(waiting)
            .add_systems(bevy::render::Render, count_waiting_pipelines);
    }
}

/// Pipelines the render world still has to compile (`usize::MAX` before it first counted):
/// shared by both worlds.
#[derive(Resource, Clone)]
struct PipelinesWaiting(std::sync::Arc<std::sync::atomic::AtomicUsize>);

impl Default for PipelinesWaiting {
    fn default() -> Self {
        Self(std::sync::Arc::new(usize::MAX.into()))
    }
}

fn count_waiting_pipelines(
    cache: Res<bevy::render::render_resource::PipelineCache>,
    waiting: Res<PipelinesWaiting>,
) {
    let n = cache.waiting_pipelines().count();
    waiting.0.store(n, std::sync::atomic::Ordering::Relaxed);
}

/// Counts frames once no pipeline is waiting; at the last one asks for the screenshot, and
/// exits once it is written (or at once without one). Waits by progress: it gives up with an
/// error only when the count of waiting pipelines has not changed for the headless stall
/// limit (`bevy_badf::headless::stall_limit`, minutes), or when the file is still missing
/// after 8 more frames and that limit — the encoding and writing run off the frame.
fn auto_exit(
    auto: Res<AutoExit>,
    waiting: Res<PipelinesWaiting>,
    mut frame: Local<u32>,
    mut compiling: Local<Option<(usize, std::time::Instant)>>,
    mut asked: Local<Option<std::time::Instant>>,
    mut commands: Commands,
    mut exit: MessageWriter<AppExit>,
) {
    let Some(frames) = auto.frames else {
        return;
    };
    let pending = waiting.0.load(std::sync::atomic::Ordering::Relaxed);
    if pending > 0 && asked.is_none() {
        match *compiling {
            Some((n, since)) if n == pending => {
                if since.elapsed() > bevy_badf::headless::stall_limit() {
                    eprintln!(
                        "{} pipelines still compiling after {} s without progress",
                        pending,
                        since.elapsed().as_secs()
                    );
                    exit.write(AppExit::error());
                }
            }
            _ => *compiling = Some((pending, std::time::Instant::now())),
        }
        return;
    }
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
            } else if *frame > frames + 8 && at.elapsed() > bevy_badf::headless::stall_limit() {
                eprintln!(
                    "the screenshot {} was not written after {} frames and {} s",
                    path.display(),
                    *frame - frames,
                    at.elapsed().as_secs()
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
