//! Scene TOML (`clamp_api::io::parse_scene`): never panics; what it accepts is finite,
//! formats and re-parses to the same scene, and its signed distance is a number.
#![no_main]
use libfuzzer_sys::fuzz_target;

#[path = "common/mod.rs"]
mod common;

use clamp_api::io::{format_scene, parse_scene};
use clamp_api::nalgebra::Vector3;
use clamp_api::SignedDistance;

fuzz_target!(|data: &[u8]| {
    let Some(text) = common::text(data) else {
        return;
    };
    let Ok(scene) = parse_scene(text, "fuzz.toml") else {
        return;
    };
    for o in scene.obstacles() {
        common::finite("position", o.position().iter().copied());
        common::finite("rpy", o.rpy().iter().copied());
        common::finite("rotation", o.rotation().matrix().iter().copied());
    }
    let out = format_scene(&scene);
    let back = parse_scene(&out, "fuzz.toml")
        .unwrap_or_else(|e| panic!("the formatted scene does not re-parse: {e}\n{out}"));
    assert_eq!(back.len(), scene.len());
    assert_eq!(format_scene(&back), out, "formatting is not a fixed point");
    for (a, b) in scene.obstacles().iter().zip(back.obstacles()) {
        assert_eq!(a.name(), b.name());
        assert_eq!(a.shape(), b.shape());
        assert_eq!(a.position(), b.position());
        assert_eq!(a.rpy(), b.rpy());
    }
    // The signed distance at a few points of the room is a number (an empty scene's is
    // +inf by convention).
    for p in [
        Vector3::zeros(),
        Vector3::new(0.3, -0.2, 0.5),
        Vector3::new(-1.0, 2.0, 0.1),
    ] {
        let d = scene.distance(&p);
        assert!(!d.is_nan(), "distance at {p:?} is NaN\n{out}");
        let (g, grad) = scene.distance_gradient(&p);
        assert!(!g.is_nan(), "distance_gradient at {p:?} is NaN\n{out}");
        if !scene.is_empty() {
            common::finite("gradient", grad.iter().copied());
        }
    }
});
