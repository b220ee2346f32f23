//! The headless waits wait for progress, not for a fixed time: a wait that sees nothing
//! advance fails after the stall limit with what it waited for, a wait that keeps advancing
//! outlives it, a screenshot that never comes fails instead of hanging, and a wgpu error that
//! stops the renderer fails the next wait at once, with wgpu's message.

use std::time::{Duration, Instant};

use bevy::prelude::*;
use bevy_badf::headless::{Headless, HeadlessError, target_image};

#[test]
fn a_wait_that_sees_nothing_advance_fails_naming_what_it_waited_for() {
    let mut app = Headless::quiet();
    app.settle(1).unwrap();
    app.set_stall_limit(Duration::from_secs(1));
    let start = Instant::now();
    let err = app
        .run_until("a condition that never holds", |_| false)
        .expect_err("a stalled wait fails");
    assert!(start.elapsed() >= Duration::from_secs(1));
    let HeadlessError::Timeout(message) = err else {
        panic!("not a timeout: {err}");
    };
    assert!(
        message.starts_with("a condition that never holds: nothing advanced for 1.0 s"),
        "{message}"
    );
    assert!(message.contains("no pipeline compiling"), "{message}");
}

#[test]
fn a_wait_that_keeps_advancing_outlives_the_stall_limit() {
    let mut app = Headless::quiet();
    app.settle(1).unwrap();
    let stall = Duration::from_secs(2);
    app.set_stall_limit(stall);
    // Each frame adds an image (an asset arriving, as a load would) and takes a tenth of the
    // stall limit: the wait runs for three stall limits and still succeeds.
    let start = Instant::now();
    // The images are kept: an asset whose last handle drops is removed on the next frame.
    let mut kept = Vec::new();
    let frames = app
        .run_until("images arriving", |world| {
            kept.push(
                world
                    .resource_mut::<Assets<Image>>()
                    .add(target_image(1, 1)),
            );
            std::thread::sleep(stall / 10);
            start.elapsed() > 3 * stall
        })
        .expect("progress keeps the wait going");
    // It outlived the stall limit three times over, on progress made frame after frame. (How
    // many frames that took depends on the machine: at most 31, fewer where a frame takes
    // longer than its sleep.)
    assert!(start.elapsed() > 3 * stall);
    assert!((4..=31).contains(&frames), "{frames} frames");
}

#[test]
fn a_screenshot_of_an_image_that_never_exists_fails_instead_of_hanging() {
    let mut app = Headless::quiet();
    app.settle(1).unwrap();
    app.set_stall_limit(Duration::from_secs(1));
    // A handle whose image is never added: no frame can capture it.
    let target = app.world().resource::<Assets<Image>>().reserve_handle();
    let err = app
        .capture_next(&target)
        .expect_err("the image never exists");
    let message = err.to_string();
    assert!(
        message.starts_with("the screenshot was not read back after "),
        "{message}"
    );
}

#[test]
fn a_wgpu_error_fails_the_next_wait_at_once_naming_it() {
    use bevy::render::render_resource::{
        Extent3d, TextureDescriptor, TextureDimension, TextureFormat, TextureUsages,
    };
    let mut app = Headless::quiet();
    app.settle(1).unwrap();
    // Longer than any run of this test: failing by a stall would show as a timeout, not as
    // the render error.
    app.set_stall_limit(Duration::from_secs(600));
    let device = app
        .app_mut()
        .sub_app(bevy::render::RenderApp)
        .world()
        .resource::<bevy::render::renderer::RenderDevice>()
        .clone();
    // A texture of zero width: a validation error, reported to the device's error handler.
    let _ = device.create_texture(&TextureDescriptor {
        label: Some("zero_width_for_the_wait_test"),
        size: Extent3d {
            width: 0,
            height: 4,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: TextureDimension::D2,
        format: TextureFormat::Rgba8Unorm,
        usage: TextureUsages::TEXTURE_BINDING,
        view_formats: &[],
    });
    let err = app
        .run_until("a condition that never holds", |_| false)
        .expect_err("a stopped renderer fails the wait");
    let HeadlessError::Render(message) = err else {
        panic!("not a render error: {err}");
    };
    assert!(
        message.starts_with("a condition that never holds: Validation error: "),
        "{message}"
    );
    assert!(
        message.contains("zero_width_for_the_wait_test"),
        "{message}"
    );
}
