use super::*;
use std::path::PathBuf;

fn data() -> Option<PathBuf> {
    // `../shared` beside the repository (CI's layout), or beside a folder above it (a
    // worktree's).
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    let found = root
        .ancestors()
        .skip(1)
        .map(|a| a.join("shared/data/robots"))
        .find(|d| d.join("panda/panda.urdf").exists());
    if found.is_none() {
        println!("skipped: no shared/data/robots beside {} or a folder above it", root.display());
    }
    found
}

#[test]
fn robot_print_pairs() {
    let Some(d) = data() else { return };
    for (r, g) in [("panda", "panda_arm"), ("ur5", "manipulator"), ("fetch", "arm_with_torso")] {
        let rb = Robot::from_urdf(
            d.join(format!("{r}/{r}.urdf")),
            Some(&d.join(format!("{r}/{r}.srdf"))),
            Some(g),
            Some(&d.join(format!("{r}/{r}_spherized.urdf"))),
        )
        .unwrap();
        let names: Vec<_> = rb
            .spheres
            .self_pairs
            .iter()
            .map(|&(a, b)| format!("{}-{}", rb.model.links[a].name, rb.model.links[b].name))
            .collect();
        println!(
            "{r}: {} spheres, {} pairs: {names:?} group {:?}",
            rb.spheres.len(),
            names.len(),
            rb.group.joint_names
        );
    }
}
