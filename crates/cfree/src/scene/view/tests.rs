//! Tests of the viewer page's encoding and size.

use super::encode::{base64, num, string};
use super::*;
use crate::collide::Shape;
use std::sync::Arc;

#[test]
fn base64_matches_the_standard() {
    assert_eq!(base64(b""), "");
    assert_eq!(base64(b"f"), "Zg==");
    assert_eq!(base64(b"fo"), "Zm8=");
    assert_eq!(base64(b"foo"), "Zm9v");
    assert_eq!(base64(b"foobar"), "Zm9vYmFy");
}

#[test]
fn a_40k_triangle_scene_is_a_small_page() {
    let mut scene =
        Scene::parse(include_str!("../../../../../scenes/narrow_passage.toml"), "np.toml", "np").unwrap();
    let ring = crate::collide::torus(0.3, 0.1, 200, 100, 0.0).unwrap();
    assert_eq!(ring.len(), 40_000);
    scene.world = crate::collide::World::new(vec![(
        Shape::Mesh(Arc::new(ring)),
        Pose::from_translation([0.5, 0.5, 0.0]),
    )])
    .unwrap();
    let view = ViewPath {
        frames: vec![scene.start.clone(), scene.goal.clone()],
        times: vec![0.0, 1.0],
        waypoints: 2,
        start: scene.start.clone(),
        ..ViewPath::default()
    };
    let page = view_html(&scene, &view).unwrap();
    let data = view_json(&scene, &view).unwrap();
    assert!(data.contains("\"triangles\":40000"), "the mesh is written once");
    let script = THREE_JS.len() + VIEWER_JS.len();
    // 20k vertices × 12 bytes and 40k triangles × 12 bytes, base64: under 1 MB.
    assert!(page.len() - script < 1 << 20, "{} bytes besides the script", page.len() - script);
    assert!(page.len() < 2 << 20, "{} bytes", page.len());
    // No frames: an error naming them.
    let empty = ViewPath { frames: vec![], times: vec![], ..ViewPath::default() };
    assert!(view_json(&scene, &empty).unwrap_err().to_string().contains("view frames"));
    let backwards = ViewPath { times: vec![1.0, 0.0], ..view };
    assert!(view_json(&scene, &backwards).unwrap_err().to_string().contains("view times"));
}

#[test]
fn strings_cannot_close_the_script() {
    assert_eq!(string("a</script>\"\n"), "\"a<\\/script>\\\"\\n\"");
    assert_eq!(num(f64::NAN), "null");
}
