//! Rendering without a window: an [`App`] with Bevy's renderer on whatever adapter wgpu finds
//! (a GPU, or lavapipe's software Vulkan), frames stepped by hand, and images read back. Used
//! by the `render` example and the GPU tests.

use std::sync::{Arc, Mutex};

use bevy::prelude::*;
use bevy::render::RenderApp;
use bevy::render::RenderPlugin;
use bevy::render::pipelined_rendering::PipelinedRenderingPlugin;
use bevy::render::render_resource::{TextureFormat, TextureUsages};
use bevy::render::settings::{WgpuSettings, WgpuSettingsPriority};
use bevy::render::view::screenshot::{Screenshot, ScreenshotCaptured};
use bevy::window::ExitCondition;

use crate::BadfPlugin;

mod compare;
pub mod layer_texels;
mod lit;
mod look;
pub mod random;
pub mod raster;
mod readback;
mod swatch;
pub mod texture;
mod wait;
pub use compare::{
    CompareError, Comparison, MAX_DESCRIBED, Tolerance, compare, compare_displayed, compare_lit,
    compare_sheet, compare_sheet_with_curvature, compare_surfaces, compare_surfaces_with_tangents,
};
pub use lit::{LightRef, SheetLights, Visibility};
pub use swatch::{SwatchScene, SwatchSheet};
pub use wait::{STALL_ENV, stall_limit};

/// Why a headless render failed.
#[derive(Debug, thiserror::Error)]
pub enum HeadlessError {
    /// A pipeline failed to compile or validate.
    #[error("pipeline error: {0}")]
    Pipeline(String),
    /// wgpu reported an error (a pipeline that failed validation, out of memory) and the
    /// renderer stopped: the message says what was waited for and wgpu's error.
    #[error("render error: {0}")]
    Render(String),
    /// Nothing advanced for the [`stall_limit`]: the message says what was pending.
    #[error("{0}")]
    Timeout(String),
}

/// A Bevy app with the renderer and [`BadfPlugin`], no window, stepped frame by frame.
pub struct Headless {
    app: App,
    /// How long a wait may see nothing advance (see [`stall_limit`]).
    stall: std::time::Duration,
}

impl Default for Headless {
    fn default() -> Self {
        Self::new()
    }
}

impl Headless {
    /// Builds the app: default plugins without a window or pipelined rendering, synchronous
    /// pipeline compilation, and [`BadfPlugin`].
    pub fn new() -> Self {
        Self::build(true, None, false)
    }

    /// As [`Headless::new`] without Bevy's `LogPlugin`: for tests, which build many apps in
    /// one process (only the first could install the global logger).
    pub fn quiet() -> Self {
        Self::build(false, None, false)
    }

    /// As [`Headless::quiet`], with `setup` run on the app before its plugins are finished
    /// (to add plugins such as Bevy's `RenderDiagnosticsPlugin`).
    pub fn quiet_with(setup: impl FnOnce(&mut App)) -> Self {
        Self::build_with(false, None, false, setup)
    }

    /// As [`Headless::quiet`], under WebGL2-class limits on whatever adapter wgpu finds:
    /// Bevy's `WgpuSettingsPriority::WebGL2` with wgpu's `Limits::downlevel_webgl2_defaults`
    /// (no storage buffers or textures, no compute shaders, 2 048-texel textures, no optional
    /// features) — what `WGPU_SETTINGS_PRIO=webgl2` gives any Bevy app.
    ///
    /// Not in the same process as an app with the default limits: Bevy decides once per
    /// process whether storage buffers exist (`bevy_render::storage_buffers_are_unsupported`),
    /// and the second app's mesh shaders then never compile (its `settle` times out).
    pub fn quiet_webgl2() -> Self {
        let settings = WgpuSettings {
            priority: WgpuSettingsPriority::WebGL2,
            limits: bevy::render::settings::WgpuLimits::downlevel_webgl2_defaults(),
            ..default()
        };
        Self::build_settings(false, None, false, settings, |_| {})
    }

    /// As [`Headless::new`], with the default asset source rooted at `root` (a folder), so
    /// files there load by their relative path.
    pub fn with_asset_root(root: impl Into<String>) -> Self {
        Self::build(true, Some(root.into()), false)
    }

    /// As [`Headless::with_asset_root`] without Bevy's `LogPlugin` (see [`Headless::quiet`]).
    pub fn quiet_with_asset_root(root: impl Into<String>) -> Self {
        Self::build(false, Some(root.into()), false)
    }

    /// A quiet app whose assets load from `root` and reload when their files change (needs
    /// Bevy's `file_watcher` feature): for hot-reload tests and tools.
    pub fn watching(root: impl Into<String>) -> Self {
        Self::build(false, Some(root.into()), true)
    }

    fn build(log: bool, asset_root: Option<String>, watch: bool) -> Self {
        Self::build_with(log, asset_root, watch, |_| {})
    }

    fn build_with(
        log: bool,
        asset_root: Option<String>,
        watch: bool,
        setup: impl FnOnce(&mut App),
    ) -> Self {
        Self::build_settings(log, asset_root, watch, WgpuSettings::default(), setup)
    }

    fn build_settings(
        log: bool,
        asset_root: Option<String>,
        watch: bool,
        settings: WgpuSettings,
        setup: impl FnOnce(&mut App),
    ) -> Self {
        let mut app = App::new();
        let mut plugins = DefaultPlugins
            .set(WindowPlugin {
                primary_window: None,
                exit_condition: ExitCondition::DontExit,
                ..default()
            })
            .set(RenderPlugin {
                render_creation: settings.into(),
                synchronous_pipeline_compilation: true,
                ..default()
            })
            .disable::<PipelinedRenderingPlugin>();
        // With the `windowed` feature Bevy's default plugins include winit, which wants the
        // main thread and a display; a headless app has neither need.
        #[cfg(feature = "windowed")]
        {
            plugins = plugins.disable::<bevy::winit::WinitPlugin>();
        }
        if let Some(root) = asset_root {
            plugins = plugins.set(AssetPlugin {
                file_path: root,
                watch_for_changes_override: watch.then_some(true),
                ..default()
            });
        }
        if !log {
            plugins = plugins.disable::<bevy::log::LogPlugin>();
        }
        app.add_plugins(plugins).add_plugins(BadfPlugin);
        app.insert_resource(bevy::render::error_handler::RenderErrorHandler(
            wait::stop_on_render_error,
        ));
        setup(&mut app);
        app.finish();
        app.cleanup();
        Self {
            app,
            stall: stall_limit(),
        }
    }

    /// Sets how long this app's waits ([`Headless::settle`], [`Headless::run_until`],
    /// [`Headless::capture_next`], [`Headless::read_f32`]) may see nothing advance before they
    /// fail; [`stall_limit`] by default.
    pub fn set_stall_limit(&mut self, limit: std::time::Duration) {
        self.stall = limit;
    }

    /// The app, to spawn a scene or change it between renders.
    pub fn app_mut(&mut self) -> &mut App {
        &mut self.app
    }

    /// The main world, to read.
    pub fn world(&self) -> &World {
        self.app.world()
    }

    /// The main world.
    pub fn world_mut(&mut self) -> &mut World {
        self.app.world_mut()
    }

    /// Pauses Bevy's virtual clock (`Time<Virtual>`, what `Time` reads in `Update` and
    /// `PostUpdate`). Called before the first frame, every frame reads 0 s: looks keyed along a
    /// `Time` axis draw their first key, the same picture on every run and machine.
    pub fn pause_clock(&mut self) {
        self.world_mut()
            .resource_mut::<bevy::time::Time<bevy::time::Virtual>>()
            .pause();
    }

    /// Runs one frame.
    pub fn update(&mut self) {
        self.app.update();
    }

    /// Runs frames until every queued pipeline is compiled (at least 4), then captures
    /// `target` and returns it as an image. Fails on a pipeline error.
    pub fn capture(&mut self, target: &Handle<Image>) -> Result<Image, HeadlessError> {
        self.settle(4)?;
        self.capture_next(target)
    }

    /// Captures the very next frame rendered into `target`, without waiting for pipelines:
    /// what a change made before this call looks like one frame later.
    ///
    /// Waits by progress (see [`stall_limit`]): each frame is waited for until the GPU has
    /// finished it, and the capture fails only if the GPU stops finishing frames, or if the
    /// screenshot has not arrived after 8 completed frames and the stall limit.
    pub fn capture_next(&mut self, target: &Handle<Image>) -> Result<Image, HeadlessError> {
        let slot: Arc<Mutex<Option<Image>>> = Arc::default();
        let out = slot.clone();
        self.app
            .world_mut()
            .spawn(Screenshot::image(target.clone()))
            .observe(move |captured: On<ScreenshotCaptured>| {
                *out.lock().expect("screenshot slot") = Some(captured.image.clone());
            });
        self.wait_for_slot(&slot, "the screenshot")
    }

    /// Runs frames, each waited for on the GPU, until `slot` is filled by a read-back that was
    /// requested before the first of them.
    fn wait_for_slot<T>(
        &mut self,
        slot: &Mutex<Option<T>>,
        what: &str,
    ) -> Result<T, HeadlessError> {
        let mut watch = wait::Watch::new(&self.app, self.stall);
        loop {
            self.app.update();
            wait::wait_gpu(&self.app, watch.limit(), what)?;
            if let Some(value) = slot.lock().expect("read-back slot").take() {
                return Ok(value);
            }
            // The copy out of the mapped buffer runs on a task pool after the GPU is done:
            // the first 8 completed frames count as progress, later ones do not, so a
            // read-back that never arrives fails after the stall limit.
            let early = watch.frames < 8;
            watch.observe(&self.app, early);
            watch.check(
                &self.app,
                &format!(
                    "{what} was not read back after {} completed frames",
                    watch.frames
                ),
            )?;
            std::thread::sleep(std::time::Duration::from_millis(1));
        }
    }

    /// Runs one frame and waits for the GPU to finish it: its wall time in milliseconds (on a
    /// software renderer, the whole frame's CPU cost). For benchmarks.
    pub fn timed_frame(&mut self) -> f64 {
        let start = std::time::Instant::now();
        self.app.update();
        self.finish_gpu();
        start.elapsed().as_secs_f64() * 1e3
    }

    /// The median of `frames` [`Headless::timed_frame`]s (ms), after every pipeline is ready
    /// and 3 warm-up frames. Fails on a pipeline error.
    pub fn median_frame_ms(&mut self, frames: u32) -> Result<f64, HeadlessError> {
        self.settle(4)?;
        for _ in 0..3 {
            self.timed_frame();
        }
        let mut times: Vec<f64> = (0..frames.max(1)).map(|_| self.timed_frame()).collect();
        times.sort_by(f64::total_cmp);
        Ok(times[times.len() / 2])
    }

    /// Blocks until the GPU has finished every submitted frame (for timing frames).
    pub fn finish_gpu(&mut self) {
        let device = self
            .app
            .sub_app(RenderApp)
            .world()
            .resource::<bevy::render::renderer::RenderDevice>();
        // An error here means a lost device, which the next frame reports itself.
        let _ = device.poll(bevy::render::render_resource::PollType::wait_indefinitely());
    }

    /// Runs at least `min_frames` frames, and more until no pipeline is waiting to compile and
    /// no key weights are being solved (then three more frames, for the solved materials to
    /// be prepared and specialized). Fails on a pipeline error, or when nothing advanced for
    /// the [`stall_limit`] (with what was still pending).
    pub fn settle(&mut self, min_frames: u32) -> Result<(), HeadlessError> {
        let mut quiet = 0;
        let mut frame = 0;
        self.advance_until("pipelines compiling, key weights solving", |app| {
            if let Some(err) = wait::pipeline_error(app) {
                return Err(err);
            }
            let solving = wait::solving(app);
            let waiting = wait::waiting_pipeline_count(app) > 0;
            quiet = if !waiting && !solving { quiet + 1 } else { 0 };
            if solving {
                std::thread::sleep(std::time::Duration::from_millis(2));
            }
            frame += 1;
            Ok(frame >= min_frames && quiet >= 3)
        })
        .map(|_| ())
    }

    /// Runs frames until `done` holds on the main world; returns how many it ran (0 when it
    /// held before the first). Fails when nothing advanced for the [`stall_limit`] — no
    /// pipeline, asset or key solve changed — naming `what` it waited for: for waits on
    /// loads, conversions, hot reloads and off-frame builds, whatever the machine's speed.
    pub fn run_until(
        &mut self,
        what: &str,
        mut done: impl FnMut(&mut World) -> bool,
    ) -> Result<u64, HeadlessError> {
        if done(self.app.world_mut()) {
            return Ok(0);
        }
        self.advance_until(what, |app| Ok(done(app.world_mut())))
    }

    /// Runs a frame, then asks `step` whether to stop, until it says so or errs; a stall (see
    /// [`stall_limit`]) is an error naming `what`.
    fn advance_until(
        &mut self,
        what: &str,
        mut step: impl FnMut(&mut App) -> Result<bool, HeadlessError>,
    ) -> Result<u64, HeadlessError> {
        let mut watch = wait::Watch::new(&self.app, self.stall);
        loop {
            self.app.update();
            watch.observe(&self.app, false);
            if step(&mut self.app)? {
                return Ok(watch.frames);
            }
            watch.check(&self.app, what)?;
            // Loads and solves run on other threads: leave them the cores.
            std::thread::sleep(std::time::Duration::from_millis(1));
        }
    }
}

/// An sRGB render-target image of `width` × `height` that can be read back.
pub fn target_image(width: u32, height: u32) -> Image {
    let mut image = Image::new_target_texture(width, height, TextureFormat::Rgba8UnormSrgb, None);
    image.texture_descriptor.usage |= TextureUsages::COPY_SRC;
    image
}
