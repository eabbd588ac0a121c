//! The ROS `camera_info` reader on a real file: the `ost.yaml` that ROS's camera calibrator
//! wrote for `../shared/datasets/ros-fisheye-800` (test gate `real-photos`), and the writer's
//! layout against it — the same keys in the same order, the same matrix shapes.

mod support;

use obscura::formats::ros_yaml::{read_ros_yaml, to_ros_yaml};
use obscura_core::camera::distortion::LensModel;

/// The top-level keys of a file, in order.
fn keys(text: &str) -> Vec<String> {
    text.lines()
        .filter(|l| !l.starts_with(' ') && l.contains(':'))
        .filter_map(|l| l.split(':').next().map(str::to_owned))
        .collect()
}

#[test]
fn the_ros_calibrators_ost_yaml_loads_and_our_layout_matches_it() {
    let dir = support::datasets::require(support::datasets::ROS_FISHEYE_800);
    let path = dir.join("ost.yaml");
    let camera = read_ros_yaml(&path).unwrap_or_else(|e| panic!("{e}"));
    // The values of the file (plumb_bob with 4 coefficients: Obscura's opencv4).
    assert_eq!(camera.model, LensModel::OpenCv4);
    assert_eq!(camera.image_size, [800, 503]);
    assert_eq!(
        camera.pinhole,
        [290.050152, 289.392837, 399.938345, 273.885669, 0.0]
    );
    assert_eq!(
        camera.distortion,
        [-0.030464, -0.019695, 0.002098, 0.001030]
    );
    let theirs = std::fs::read_to_string(&path).unwrap();
    let ours = to_ros_yaml(&camera, "narrow_stereo");
    assert_eq!(keys(&ours), keys(&theirs));
    for shape in [
        "rows: 3\n  cols: 3",
        "rows: 1\n  cols: 4",
        "rows: 3\n  cols: 4",
    ] {
        assert!(ours.contains(shape) && theirs.contains(shape), "{shape}");
    }
}
