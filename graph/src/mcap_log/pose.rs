//! The vehicle pose for Foxglove's 3D panel: `/tf` as `tf2_msgs/msg/TFMessage` (CDR,
//! parent -> child), and one `foxglove.SceneUpdate` (JSON) at t = 0 that draws a
//! plus-configuration quadrotor body locked to the child frame.

/// The ros2msg definition of `tf2_msgs/msg/TFMessage` with its dependencies, in the
/// concatenated form ROS 2 bags and Foxglove use.
pub const TF_SCHEMA: &str = "geometry_msgs/TransformStamped[] transforms
================================================================================
MSG: geometry_msgs/TransformStamped
std_msgs/Header header
string child_frame_id
geometry_msgs/Transform transform
================================================================================
MSG: std_msgs/Header
builtin_interfaces/Time stamp
string frame_id
================================================================================
MSG: builtin_interfaces/Time
int32 sec
uint32 nanosec
================================================================================
MSG: geometry_msgs/Transform
geometry_msgs/Vector3 translation
geometry_msgs/Quaternion rotation
================================================================================
MSG: geometry_msgs/Vector3
float64 x
float64 y
float64 z
================================================================================
MSG: geometry_msgs/Quaternion
float64 x
float64 y
float64 z
float64 w
";

/// A JSON schema for `foxglove.SceneUpdate`, enough for readers that validate; Foxglove
/// recognises the schema by its name.
pub const SCENE_SCHEMA: &str = r#"{"title":"foxglove.SceneUpdate","type":"object","properties":{"deletions":{"type":"array"},"entities":{"type":"array"}}}"#;

/// (w, x, y, z) of the Z-Y-X Euler angles (roll φ, pitch θ, yaw ψ): R = Rz(ψ)·Ry(θ)·Rx(φ),
/// the rotation of the paper's eq. 2.
pub fn euler_to_quaternion(roll: f64, pitch: f64, yaw: f64) -> [f64; 4] {
    let (sr, cr) = (roll / 2.0).sin_cos();
    let (sp, cp) = (pitch / 2.0).sin_cos();
    let (sy, cy) = (yaw / 2.0).sin_cos();
    [
        cr * cp * cy + sr * sp * sy,
        sr * cp * cy - cr * sp * sy,
        cr * sp * cy + sr * cp * sy,
        cr * cp * sy - sr * sp * cy,
    ]
}

fn align(buf: &mut Vec<u8>, n: usize) {
    // CDR aligns each primitive to its size, counted from the byte after the 4-byte
    // encapsulation header.
    while (buf.len() - 4) % n != 0 {
        buf.push(0);
    }
}

fn put_string(buf: &mut Vec<u8>, s: &str) {
    align(buf, 4);
    buf.extend_from_slice(&(s.len() as u32 + 1).to_le_bytes());
    buf.extend_from_slice(s.as_bytes());
    buf.push(0);
}

/// Encodes one TFMessage with one transform into `buf` (cleared first).
/// `attitude` is roll, pitch, yaw, or a quaternion w, x, y, z.
pub fn encode_tf(
    buf: &mut Vec<u8>,
    t_ns: u64,
    parent: &str,
    child: &str,
    position: [f64; 3],
    attitude: &[f64],
) {
    let q = match *attitude {
        [r, p, y] => euler_to_quaternion(r, p, y),
        [w, x, y, z] => {
            let n = (w * w + x * x + y * y + z * z).sqrt();
            if n > 0.0 {
                [w / n, x / n, y / n, z / n]
            } else {
                [1.0, 0.0, 0.0, 0.0]
            }
        }
        _ => [1.0, 0.0, 0.0, 0.0],
    };
    buf.clear();
    buf.extend_from_slice(&[0, 1, 0, 0]);
    buf.extend_from_slice(&1u32.to_le_bytes()); // one transform
    buf.extend_from_slice(&((t_ns / 1_000_000_000) as i32).to_le_bytes());
    buf.extend_from_slice(&((t_ns % 1_000_000_000) as u32).to_le_bytes());
    put_string(buf, parent);
    put_string(buf, child);
    align(buf, 8);
    for v in position.iter().chain(&[q[1], q[2], q[3], q[0]]) {
        buf.extend_from_slice(&v.to_le_bytes());
    }
}

/// The scene at t = 0: a body, four arms and four rotor discs in frame `frame`.
pub fn scene_json(frame: &str, arm: f64) -> String {
    let pose = |x: f64, y: f64, z: f64, qz: f64, qw: f64| {
        format!(
            r#"{{"position":{{"x":{x},"y":{y},"z":{z}}},"orientation":{{"x":0,"y":0,"z":{qz},"w":{qw}}}}}"#
        )
    };
    let color = |r: f64, g: f64, b: f64| format!(r#"{{"r":{r},"g":{g},"b":{b},"a":1}}"#);
    let cube = |p: String, sx: f64, sy: f64, sz: f64, c: String| {
        format!(r#"{{"pose":{p},"size":{{"x":{sx},"y":{sy},"z":{sz}}},"color":{c}}}"#)
    };
    let s = std::f64::consts::FRAC_1_SQRT_2;
    let cubes = [
        cube(
            pose(0.0, 0.0, 0.0, 0.0, 1.0),
            0.12,
            0.12,
            0.05,
            color(0.2, 0.2, 0.2),
        ),
        cube(
            pose(arm / 2.0, 0.0, 0.0, 0.0, 1.0),
            arm,
            0.02,
            0.02,
            color(0.8, 0.1, 0.1),
        ),
        cube(
            pose(-arm / 2.0, 0.0, 0.0, 0.0, 1.0),
            arm,
            0.02,
            0.02,
            color(0.9, 0.9, 0.9),
        ),
        cube(
            pose(0.0, arm / 2.0, 0.0, s, s),
            arm,
            0.02,
            0.02,
            color(0.9, 0.9, 0.9),
        ),
        cube(
            pose(0.0, -arm / 2.0, 0.0, s, s),
            arm,
            0.02,
            0.02,
            color(0.9, 0.9, 0.9),
        ),
    ];
    let rotors: Vec<String> = [(arm, 0.0), (0.0, arm), (-arm, 0.0), (0.0, -arm)]
        .iter()
        .map(|&(x, y)| {
            format!(
                r#"{{"pose":{},"size":{{"x":0.24,"y":0.24,"z":0.01}},"bottom_scale":1,"top_scale":1,"color":{{"r":0.3,"g":0.6,"b":1,"a":0.5}}}}"#,
                pose(x, y, 0.03, 0.0, 1.0)
            )
        })
        .collect();
    format!(
        r#"{{"deletions":[],"entities":[{{"timestamp":{{"sec":0,"nsec":0}},"frame_id":"{frame}","id":"body","lifetime":{{"sec":0,"nsec":0}},"frame_locked":true,"metadata":[],"arrows":[],"cubes":[{}],"spheres":[],"cylinders":[{}],"lines":[],"triangles":[],"texts":[],"models":[]}}]}}"#,
        cubes.join(","),
        rotors.join(",")
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quaternion_of_pure_yaw_and_roll() {
        let q = euler_to_quaternion(0.0, 0.0, std::f64::consts::FRAC_PI_2);
        let h = std::f64::consts::FRAC_1_SQRT_2;
        assert!((q[0] - h).abs() < 1e-15 && (q[3] - h).abs() < 1e-15 && q[1] == 0.0 && q[2] == 0.0);
        let q = euler_to_quaternion(0.3, 0.0, 0.0);
        assert!((q[1] - 0.15f64.sin()).abs() < 1e-15);
    }

    #[test]
    fn tf_layout_follows_cdr_alignment() {
        let mut b = Vec::new();
        encode_tf(
            &mut b,
            1_500_000_000,
            "world",
            "base_link",
            [1.0, 2.0, 3.0],
            &[0.0, 0.0, 0.0],
        );
        // header 4, count 4, sec 4, nsec 4, "world\0" len 4 + 6, pad 2, "base_link\0"
        // len 4 + 10, pad to 8, then 7 doubles.
        assert_eq!(&b[8..12], &1i32.to_le_bytes());
        assert_eq!(&b[12..16], &500_000_000u32.to_le_bytes());
        assert_eq!(&b[16..20], &6u32.to_le_bytes());
        let trans = b.len() - 56;
        assert_eq!((trans - 4) % 8, 0);
        assert_eq!(&b[trans..trans + 8], &1.0f64.to_le_bytes());
        assert_eq!(&b[b.len() - 8..], &1.0f64.to_le_bytes(), "w last");
        assert!(serde_yaml::from_str::<serde_yaml::Value>(&scene_json("base_link", 0.225)).is_ok());
    }
}
