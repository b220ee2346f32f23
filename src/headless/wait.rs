//! Waiting on a headless app by progress, not by time: a wait fails only when nothing it can
//! see has advanced for [`stall_limit`] — no pipeline queued or finished, no asset added, no
//! key-weight solve started or finished, no frame completed by the GPU — so a machine twice as
//! slow waits twice as long, and a real hang still fails, with what was pending.

use std::time::{Duration, Instant};

use bevy::prelude::*;
use bevy::render::RenderApp;
use bevy::render::render_resource::{
    CachedPipelineState, PipelineCache, PipelineDescriptor, PollType,
};
use bevy::render::renderer::RenderDevice;
use bevy::shader::ShaderCacheError;

use super::HeadlessError;
use crate::material::{BadfMaterial, KeyWeightCache};

/// The environment variable that overrides [`stall_limit`], in whole seconds (≥ 1).
pub const STALL_ENV: &str = "BADF_HEADLESS_STALL_S";

/// How long a headless wait goes with nothing advancing before it fails: 300 s, or
/// [`STALL_ENV`] seconds when that variable holds a whole number ≥ 1. Minutes, so that only
/// a hang reaches it — a slow machine keeps advancing.
pub fn stall_limit() -> Duration {
    let secs = std::env::var(STALL_ENV)
        .ok()
        .and_then(|s| s.trim().parse::<u64>().ok())
        .filter(|&s| s >= 1)
        .unwrap_or(300);
    Duration::from_secs(secs)
}

/// What a wait can see of the app's progress; any change counts as progress.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
struct Snapshot {
    /// Pipelines in the cache, and those ready.
    pipelines: usize,
    ready: usize,
    /// Pipelines still queued or creating (see [`each_waiting`]).
    waiting: usize,
    /// Key weights being solved off the frame.
    solving: bool,
    /// Images, meshes, shaders and BADF materials in their `Assets` (loads arriving).
    assets: [usize; 4],
}

/// Tracks progress over a wait: when it last advanced, and what is pending.
pub(super) struct Watch {
    last: Snapshot,
    since: Instant,
    limit: Duration,
    /// Frames run, and frames the GPU completed, since the wait began.
    pub(super) frames: u64,
}

impl Watch {
    pub(super) fn new(app: &App, limit: Duration) -> Self {
        Self {
            last: snapshot(app),
            since: Instant::now(),
            limit,
            frames: 0,
        }
    }

    /// Notes the state after a frame; `completed` says the GPU finished one (progress too).
    pub(super) fn observe(&mut self, app: &App, completed: bool) {
        self.frames += 1;
        let now = snapshot(app);
        if now != self.last || completed {
            self.last = now;
            self.since = Instant::now();
        }
    }

    /// `Err` once nothing advanced for the stall limit: `what` was being waited for.
    pub(super) fn check(&self, app: &App, what: &str) -> Result<(), HeadlessError> {
        if let Some(RenderFailure(error)) = app.world().get_resource::<RenderFailure>() {
            return Err(HeadlessError::Render(format!("{what}: {error}")));
        }
        if self.since.elapsed() < self.limit {
            return Ok(());
        }
        Err(HeadlessError::Timeout(format!(
            "{what}: nothing advanced for {:.1} s ({} frames run; {}); raise {STALL_ENV} if \
             this machine needs longer",
            self.limit.as_secs_f64(),
            self.frames,
            pending(app)
        )))
    }

    /// The stall limit this wait uses.
    pub(super) fn limit(&self) -> Duration {
        self.limit
    }
}

/// The first wgpu error (validation, out of memory) that stopped the renderer, recorded by
/// [`stop_on_render_error`]: a wait fails on it at once instead of stalling.
#[derive(Resource)]
pub(super) struct RenderFailure(String);

/// A headless app's [`RenderErrorHandler`](bevy::render::error_handler::RenderErrorHandler):
/// keeps the first error for the waits and stops rendering (Bevy's default handler exits the
/// app, which a stepped app never sees).
pub(super) fn stop_on_render_error(
    error: &bevy::render::error_handler::RenderError,
    main_world: &mut World,
    _render_world: &mut World,
) -> bevy::render::error_handler::RenderErrorPolicy {
    if !main_world.contains_resource::<RenderFailure>() {
        main_world.insert_resource(RenderFailure(format!(
            "{:?} error: {}",
            error.ty, error.description
        )));
    }
    bevy::render::error_handler::RenderErrorPolicy::StopRendering
}

/// Blocks until the GPU has finished every submitted frame, or `limit` passes (then `Err`).
pub(super) fn wait_gpu(app: &App, limit: Duration, what: &str) -> Result<(), HeadlessError> {
    let device = app.sub_app(RenderApp).world().resource::<RenderDevice>();
    match device.poll(PollType::Wait {
        submission_index: None,
        timeout: Some(limit),
    }) {
        Err(wgpu_types::PollError::Timeout) => Err(HeadlessError::Timeout(format!(
            "{what}: the GPU did not finish a frame within {:.1} s; raise {STALL_ENV} if \
                 this machine needs longer",
            limit.as_secs_f64()
        ))),
        // A lost device shows in the next frame's own errors.
        _ => Ok(()),
    }
}

/// The first pipeline error that will not resolve by itself (a shader still loading is
/// retried by the cache).
pub(super) fn pipeline_error(app: &App) -> Option<HeadlessError> {
    let cache = app.sub_app(RenderApp).world().resource::<PipelineCache>();
    cache.pipelines().find_map(|p| match &p.state {
        CachedPipelineState::Err(
            ShaderCacheError::ShaderNotLoaded(_) | ShaderCacheError::ShaderImportNotYetAvailable,
        ) => None,
        CachedPipelineState::Err(err) => {
            let label = match &p.descriptor {
                PipelineDescriptor::RenderPipelineDescriptor(d) => d.label.clone(),
                PipelineDescriptor::ComputePipelineDescriptor(d) => d.label.clone(),
            };
            // A composer error names the module it failed in (the text shows no module).
            let debug = format!("{err:?}");
            let source = ["Module { name: \"", "Constructing { path: \""]
                .iter()
                .find_map(|key| debug.split_once(key))
                .and_then(|(_, rest)| rest.split_once('"'))
                .map_or(String::new(), |(name, _)| format!(" (in {name})"));
            let label = label.as_deref().unwrap_or("unlabelled pipeline");
            Some(HeadlessError::Pipeline(format!("{label}: {err}{source}")))
        }
        _ => None,
    })
}

/// Whether key weights are being solved off the frame.
pub(super) fn solving(app: &App) -> bool {
    app.world().resource::<KeyWeightCache>().is_solving()
}

/// The descriptors (`None` for an unknown id) of the pipelines still waiting to compile, each
/// given to `f`. Without compute (WebGL2-class limits) Bevy still queues compute pipelines
/// whose shaders it never loads (its sparse buffer updates): those never finish, and are
/// skipped.
fn each_waiting(app: &App, mut f: impl FnMut(Option<&PipelineDescriptor>)) {
    let render = app.sub_app(RenderApp).world();
    let cache = render.resource::<PipelineCache>();
    let compute = render
        .resource::<RenderDevice>()
        .limits()
        .max_compute_workgroups_per_dimension
        > 0;
    if cache.waiting_pipelines().next().is_none() {
        return;
    }
    let pipelines: Vec<_> = cache.pipelines().collect();
    for id in cache.waiting_pipelines() {
        match pipelines.get(id).map(|p| &p.descriptor) {
            Some(d @ PipelineDescriptor::RenderPipelineDescriptor(_)) => f(Some(d)),
            Some(d @ PipelineDescriptor::ComputePipelineDescriptor(_)) if compute => f(Some(d)),
            Some(_) => {}
            None => f(None),
        }
    }
}

/// How many pipelines are still waiting to compile (see [`each_waiting`]): checked every
/// frame, so it allocates nothing.
pub(super) fn waiting_pipeline_count(app: &App) -> usize {
    let mut n = 0;
    each_waiting(app, |_| n += 1);
    n
}

/// The labels of the pipelines still waiting to compile, for a stall's message.
fn waiting_labels(app: &App) -> Vec<String> {
    let mut labels = Vec::new();
    each_waiting(app, |d| {
        labels.push(match d {
            Some(PipelineDescriptor::RenderPipelineDescriptor(d)) => {
                d.label.as_deref().unwrap_or("render pipeline").to_owned()
            }
            Some(PipelineDescriptor::ComputePipelineDescriptor(d)) => {
                d.label.as_deref().unwrap_or("compute pipeline").to_owned()
            }
            None => "an unknown pipeline".to_owned(),
        })
    });
    labels
}

fn snapshot(app: &App) -> Snapshot {
    let cache = app.sub_app(RenderApp).world().resource::<PipelineCache>();
    let world = app.world();
    let count = |n: Option<usize>| n.unwrap_or(0);
    Snapshot {
        pipelines: cache.pipelines().count(),
        ready: cache
            .pipelines()
            .filter(|p| matches!(p.state, CachedPipelineState::Ok(_)))
            .count(),
        waiting: waiting_pipeline_count(app),
        solving: solving(app),
        assets: [
            count(world.get_resource::<Assets<Image>>().map(|a| a.len())),
            count(world.get_resource::<Assets<Mesh>>().map(|a| a.len())),
            count(world.get_resource::<Assets<Shader>>().map(|a| a.len())),
            count(
                world
                    .get_resource::<Assets<BadfMaterial>>()
                    .map(|a| a.len()),
            ),
        ],
    }
}

/// What is still pending, in words, for a stall's message.
fn pending(app: &App) -> String {
    let waiting = waiting_labels(app);
    let mut parts = Vec::new();
    if !waiting.is_empty() {
        let shown: Vec<&str> = waiting.iter().take(5).map(String::as_str).collect();
        let more = waiting.len().saturating_sub(shown.len());
        parts.push(format!(
            "{} pipelines still compiling: {}{}",
            waiting.len(),
            shown.join(", "),
            if more > 0 {
                format!(" and {more} more")
            } else {
                String::new()
            }
        ));
    }
    if solving(app) {
        parts.push("key weights still solving".to_owned());
    }
    if parts.is_empty() {
        "no pipeline compiling, no key weights solving".to_owned()
    } else {
        parts.join("; ")
    }
}
