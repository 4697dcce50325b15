//! `skelsim walk` end to end: what the walk refuses before it plans, its flags, and the
//! roles it finds from the figure's structure (never from names or file names).

mod common;

use common::*;
use skel_frames::{read_frames, Frames};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::time::Duration;

/// A walk that would make more frames than `--max-frames` allows is refused at once (E0409,
/// exit 1), before it is planned: planning 10 000 steps, or a target 100 km away, used to
/// take minutes and then fail, or never end. The timeout only keeps a regression from
/// hanging the suite; the refusal takes milliseconds.
#[test]
fn a_walk_too_long_for_the_frame_limit_is_refused_before_it_is_planned() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("walk.json");
    for args in [
        &["--steps", "10000"][..],
        &["--to", "0", "100000"][..],
        &["--steps", "8", "--max-frames", "100"][..],
    ] {
        let output = skelsim()
            .args(["walk", "human", "-o"])
            .arg(&out)
            .args(args)
            .timeout(Duration::from_secs(60))
            .output()
            .unwrap();
        let stderr = stderr_of(&output);
        assert_eq!(output.status.code(), Some(1), "{args:?}: {stderr}");
        assert!(stderr.contains("E0409"), "{args:?}: {stderr}");
        assert!(stderr.contains("would make at least"), "{args:?}: {stderr}");
        assert!(!out.exists(), "{args:?} wrote frames");
    }
}

/// `--max-frames` counts the initial pose: the default 8-step walk makes 174 frames.
#[test]
fn max_frames_is_the_limit_the_walk_is_checked_against() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("walk.json");
    skelsim()
        .args(["walk", "human", "--max-frames", "174", "-o"])
        .arg(&out)
        .assert()
        .success();
    let frames = std::fs::read_to_string(&out).unwrap();
    assert_eq!(frames.matches("\"positions\"").count(), 174);
    let output = skelsim()
        .args(["walk", "human", "--max-frames", "173", "-o"])
        .arg(dir.path().join("short.json"))
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(1), "{}", stderr_of(&output));
    assert!(stderr_of(&output).contains("E0409"));
}

/// `text` with every word in `names` replaced by its new name (comments too: harmless).
fn rename_words(text: &str, names: &HashMap<String, String>) -> String {
    let mut out = String::with_capacity(text.len());
    let mut word = String::new();
    let flush = |word: &mut String, out: &mut String| {
        out.push_str(names.get(word.as_str()).unwrap_or(word));
        word.clear();
    };
    for c in text.chars() {
        if c.is_ascii_alphanumeric() || c == '_' {
            word.push(c);
        } else {
            flush(&mut word, &mut out);
            out.push(c);
        }
    }
    flush(&mut word, &mut out);
    out
}

/// A bundled figure written to `dir` as `NAME.skel` and `.coords` with every joint but
/// `body` (the language's mandatory top node) renamed to a meaningless `jNN`, numbered
/// from the coordinate file's end, its declarations and coordinate lines in reverse order.
/// Returns the skeleton's path and the new names.
fn renamed(figure: &str, dir: &Path, name: &str) -> (PathBuf, HashMap<String, String>) {
    let read = |ext: &str| {
        std::fs::read_to_string(Path::new(ROOT).join(format!("skeletons/{figure}.{ext}"))).unwrap()
    };
    let (skel, coords) = (read("skel"), read("coords"));
    let joints: Vec<String> = coords
        .lines()
        .filter_map(|l| l.split(':').next())
        .map(|n| n.trim().to_string())
        .filter(|n| !n.is_empty() && n != "body")
        .collect();
    let names: HashMap<String, String> = joints
        .iter()
        .rev()
        .enumerate()
        .map(|(i, n)| (n.clone(), format!("j{i:02}")))
        .collect();
    let start = skel.find("begin body").expect("a description");
    let mut declarations: Vec<String> = skel[..start]
        .split("*/")
        .map(|chunk| chunk.split("/*").next().unwrap_or(""))
        .collect::<String>()
        .split(';')
        .map(str::trim)
        .filter(|d| !d.is_empty())
        .map(|d| format!("{};\n", rename_words(d, &names)))
        .collect();
    declarations.reverse();
    let skel = format!(
        "{}\n{}",
        declarations.concat(),
        rename_words(&skel[start..], &names)
    );
    let mut lines: Vec<String> = coords.lines().map(|l| rename_words(l, &names)).collect();
    lines.reverse();
    let path = dir.join(format!("{name}.skel"));
    std::fs::write(&path, skel).unwrap();
    std::fs::write(path.with_extension("coords"), lines.join("\n") + "\n").unwrap();
    (path, names)
}

/// Runs `skelsim walk FIGURE ARGS -o OUT` (which must succeed) and reads the frames.
fn walk(figure: &Path, args: &[&str], out: &Path) -> Frames {
    skelsim()
        .arg("walk")
        .arg(figure)
        .args(args)
        .arg("-o")
        .arg(out)
        .assert()
        .success();
    read_frames(&std::fs::read_to_string(out).unwrap()).unwrap()
}

/// The largest difference between two walks' positions, joint by joint through `same`
/// (the second walk's joint for each of the first's).
fn largest_difference(a: &Frames, b: &Frames, same: &dyn Fn(&str) -> String) -> f64 {
    assert_eq!(a.frames.len(), b.frames.len(), "as many frames");
    let index: HashMap<&str, usize> = b
        .joints
        .iter()
        .enumerate()
        .map(|(i, j)| (j.name.as_str(), i))
        .collect();
    let mut worst: f64 = 0.0;
    for (i, joint) in a.joints.iter().enumerate() {
        let k = index[same(&joint.name).as_str()];
        for (fa, fb) in a.frames.iter().zip(&b.frames) {
            for c in 0..3 {
                worst = worst.max((fa.positions[i][c] - fb.positions[k][c]).abs());
            }
        }
    }
    worst
}

/// The bundled human with every joint renamed (`l_hip` is `j43` now...), its declarations
/// and coordinate lines reordered, walks exactly as the bundled human does, up to names:
/// the legs, feet, pelvis and arms are found from the tree and the coordinates.
#[test]
fn a_renamed_human_walks_as_the_bundled_one() {
    let dir = tempfile::tempdir().unwrap();
    let (path, names) = renamed("human", dir.path(), "someone");
    let bundled = walk(
        Path::new("human"),
        &["--steps", "4"],
        &dir.path().join("a.json"),
    );
    let other = walk(&path, &["--steps", "4"], &dir.path().join("b.json"));
    let same = |n: &str| names.get(n).cloned().unwrap_or_else(|| n.to_string());
    assert_eq!(largest_difference(&bundled, &other, &same), 0.0);
    // And it walked: the pelvis went forward by about 4 steps of 0.70 m.
    let pelvis = bundled
        .joints
        .iter()
        .position(|j| j.name == "pelvis")
        .unwrap();
    let z = bundled.frames.last().unwrap().positions[pelvis][2];
    assert!((2.6..3.0).contains(&z), "pelvis ends at z {z}");
}

/// The dragon renamed and saved as `lizard.skel` is walked with the tripod gait (the path
/// used to decide: only a path with `dragon` in it got `tripod`), exactly as the dragon.
#[test]
fn a_renamed_dragon_saved_as_a_lizard_walks_the_tripod_gait() {
    let dir = tempfile::tempdir().unwrap();
    let (path, names) = renamed("dragon", dir.path(), "lizard");
    let bundled = walk(
        Path::new("dragon"),
        &["--steps", "2", "--strict"],
        &dir.path().join("a.json"),
    );
    let other = walk(
        &path,
        &["--steps", "2", "--strict"],
        &dir.path().join("b.json"),
    );
    let same = |n: &str| names.get(n).cloned().unwrap_or_else(|| n.to_string());
    assert_eq!(largest_difference(&bundled, &other, &same), 0.0);
    let roles = skelsim()
        .arg("walk")
        .arg(&path)
        .arg("--roles")
        .output()
        .unwrap();
    let table = String::from_utf8(roles.stdout).unwrap();
    assert!(table.contains("6 legs: `tripod`"), "{table}");
}

/// The human described right side first (legs and arms): sides come from the coordinates
/// (+x is the figure's left), not from the order, so the walk is the same.
#[test]
fn the_human_described_right_side_first_walks_the_same() {
    let dir = tempfile::tempdir().unwrap();
    let read = |ext: &str| {
        std::fs::read_to_string(Path::new(ROOT).join(format!("skeletons/human.{ext}"))).unwrap()
    };
    let skel = read("skel");
    let swap = |text: &str, a: &str, b: &str| {
        let (i, j) = (text.find(a).unwrap(), text.find(b).unwrap());
        assert!(i < j);
        format!("{}{}{}{}", &text[..i], b, &text[i + a.len()..j], a) + &text[j + b.len()..]
    };
    let left_leg = "(l_hip l_knee begin l_ankle (l_balloffoot l_toe) (l_heel) end)";
    let right_leg = "(r_hip r_knee begin r_ankle (r_balloffoot r_toe) (r_heel) end)";
    let arm = |s: &str| {
        let start = skel.find(&format!("({s}_clavicle")).unwrap();
        let end = skel[start..].find("end /*").unwrap() + start;
        let close = skel[end..].find(')').unwrap() + end + 1;
        skel[start..close].to_string()
    };
    let (left_arm, right_arm) = (arm("l"), arm("r"));
    let mirrored = swap(&swap(&skel, left_leg, right_leg), &left_arm, &right_arm);
    let path = dir.path().join("mirror.skel");
    std::fs::write(&path, mirrored).unwrap();
    std::fs::write(path.with_extension("coords"), read("coords")).unwrap();
    let bundled = walk(
        Path::new("human"),
        &["--steps", "2"],
        &dir.path().join("a.json"),
    );
    let other = walk(&path, &["--steps", "2"], &dir.path().join("b.json"));
    assert!(largest_difference(&bundled, &other, &|n| n.to_string()) < 1e-9);
}

#[test]
fn roles_prints_the_legs_feet_pelvis_and_arms_found() {
    let output = skelsim()
        .args(["walk", "human", "--roles"])
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(0), "{}", stderr_of(&output));
    assert_eq!(
        String::from_utf8(output.stdout).unwrap(),
        "`<bundled>/human.skel`: 2 legs: `walk` (the ground: y = 0, the lowest joint `l_toe`)
leg  side   place  hip    knee    ankle    ball          toe    heel
1    left   -      l_hip  l_knee  l_ankle  l_balloffoot  l_toe  l_heel
2    right  -      r_hip  r_knee  r_ankle  r_balloffoot  r_toe  r_heel
pelvis: pelvis
arm  side   shoulder    elbow
1    left   l_shoulder  l_elbow
2    right  r_shoulder  r_elbow
"
    );
    let output = skelsim()
        .args(["walk", "dragon", "--roles"])
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(0), "{}", stderr_of(&output));
    let table = String::from_utf8(output.stdout).unwrap();
    for line in [
        "`<bundled>/dragon.skel`: 6 legs: `tripod`",
        "1    left   front   l_fshoulder  l_felbow  l_fwrist  -     -    -     A",
        "2    left   middle  l_mshoulder  l_melbow  l_mwrist  -     -    -     B",
        "6    right  hind    r_hip        r_hknee   r_hankle  -     -    -     B",
        "arms: -",
    ] {
        assert!(table.contains(line), "{line:?} in\n{table}");
    }
    // Nothing is walked: no frames are written.
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("walk.json");
    skelsim()
        .args(["walk", "human", "--roles", "-o"])
        .arg(&out)
        .assert()
        .success();
    assert!(!out.exists());
}

/// A one-legged figure (and the bundled hand) is refused with a diagnostic that says what
/// was found and points at the figure's files, not at the generated script line.
#[test]
fn a_figure_without_two_or_six_legs_is_refused_in_its_own_files() {
    let dir = tempfile::tempdir().unwrap();
    let skel = dir.path().join("pogo.skel");
    std::fs::write(
        &skel,
        "hip: x -90 90;\nknee: x 0 135;\nankle: x -20 50;\n\nbegin body\n  (hip knee ankle toe)\nend\n",
    )
    .unwrap();
    std::fs::write(
        skel.with_extension("coords"),
        "body: 0 1 0;\nhip: 0 0.9 0;\nknee: 0 0.5 0;\nankle: 0 0.08 0;\ntoe: 0 0 0.15;\n",
    )
    .unwrap();
    let out = dir.path().join("walk.json");
    for roles in [false, true] {
        let mut command = skelsim();
        command.arg("walk").arg(&skel);
        if roles {
            command.arg("--roles");
        }
        let output = command.arg("-o").arg(&out).output().unwrap();
        let stderr = stderr_of(&output);
        assert_eq!(output.status.code(), Some(1), "{stderr}");
        assert!(
            stderr.contains("[E0413] Error: skelsim walks figures with 2 legs (`walk`) or 6 (`tripod`): the figure has 1 leg (`hip` `knee` `ankle`)")
                && stderr.contains("pogo.skel:6:4 ]"),
            "{stderr}"
        );
        assert!(!stderr.contains("<walk>"), "{stderr}");
        assert!(!out.exists());
    }
    // `--program walk` asks for two legs, and is refused the same way.
    let output = skelsim()
        .arg("walk")
        .arg(&skel)
        .args(["--program", "walk", "-o"])
        .arg(&out)
        .output()
        .unwrap();
    let stderr = stderr_of(&output);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("`walk` needs two legs, one on each side: the figure has 1 leg"),
        "{stderr}"
    );
    assert!(
        stderr.contains("pogo.coords:5:1"),
        "the ground's joint: {stderr}"
    );
    assert!(!stderr.contains("<walk>"), "{stderr}");
    let output = skelsim()
        .args(["walk", "hand", "-o"])
        .arg(&out)
        .output()
        .unwrap();
    let stderr = stderr_of(&output);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("the figure has 0 legs"), "{stderr}");
    assert!(stderr.contains("<bundled>/hand.skel:58:7"), "{stderr}");
    assert!(
        stderr.contains("reaches the ground at `thumb2` but is not a leg"),
        "{stderr}"
    );
}

/// `--speed` walks at a speed (Boulic et al. 1990), and a speed outside the model's range is
/// refused with the range, before anything is written (exit 1).
#[test]
fn speed_sets_the_walk_and_is_refused_outside_the_model() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("walk.json");
    let frames = walk(Path::new("human"), &["--speed", "1.1", "--strict"], &out);
    let pelvis = frames
        .joints
        .iter()
        .position(|j| j.name == "pelvis")
        .unwrap();
    let z = frames.frames.last().unwrap().positions[pelvis][2];
    // 8 steps of 1.346 √(1.1 / 0.92) × 0.92 / 2 = 0.677 m.
    assert!(
        (z / (8.0 * 0.677) - 1.0).abs() < 0.05,
        "pelvis ends at z {z}"
    );
    let fast = dir.path().join("fast.json");
    let output = skelsim()
        .args(["walk", "human", "--speed", "9", "-o"])
        .arg(&fast)
        .output()
        .unwrap();
    let stderr = stderr_of(&output);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("speeds above 0 and up to 2.76"), "{stderr}");
    assert!(!fast.exists());
}

/// CMU subject 11 imported (`skelsim import`) at `scale`, into `dir`: its `.skel`.
fn import_cmu(dir: &Path, scale: f64) -> PathBuf {
    skelsim()
        .arg("import")
        .arg(skel_testkit::mocap_path("11.asf"))
        .arg("--scale")
        .arg(scale.to_string())
        .arg("-o")
        .arg(dir)
        .assert()
        .success();
    dir.join("11.skel")
}

/// An imported motion-capture figure (CMU subject 11, a figure we did not write): its legs,
/// sides (from the hips: `lhipjoint` and `rhipjoint` both start at the root), arms and
/// pelvis (the root: the legs hang from it) are found, and its feet, `lfoot ltoes
/// ltoes_end` with no heel joint, get a heel made from them.
#[test]
fn an_imported_cmu_figure_s_roles_are_found_and_its_heel_made() {
    let dir = tempfile::tempdir().unwrap();
    let skel = import_cmu(dir.path(), 1.0);
    let output = skelsim()
        .arg("walk")
        .arg(&skel)
        .arg("--roles")
        .output()
        .unwrap();
    let stderr = stderr_of(&output);
    let table = String::from_utf8(output.stdout).unwrap();
    assert_eq!(output.status.code(), Some(0), "{stderr}");
    for line in [
        "2 legs: `walk`",
        "1    left   -      lfemur  ltibia  lfoot  ltoes  ltoes_end  (made)",
        "2    right  -      rfemur  rtibia  rfoot  rtoes  rtoes_end  (made)",
        "pelvis: body",
        "1    left   lhumerus  lradius",
        "2    right  rhumerus  rradius",
    ] {
        assert!(table.contains(line), "{line:?} in\n{table}");
    }
}

/// `skelsim analyze --json` of `frames` (on the ground `ground`, checked against the
/// figure `skel`'s ranges).
fn analysis(frames: &Path, skel: &Path, ground: f64) -> serde_json::Value {
    let output = skelsim()
        .arg("analyze")
        .arg(frames)
        .arg("--figure")
        .arg(skel)
        .arg("--ground")
        .arg(ground.to_string())
        .arg("--json")
        .output()
        .unwrap();
    assert!(output.status.success(), "{}", stderr_of(&output));
    serde_json::from_slice(&output.stdout).unwrap()
}

/// CMU subject 11 walks (issue 15, item 2): imported at CMU's scale (metres) and at scale
/// 1 (the ASF's own units), walked with `--strict` (no request shortened by a range), and
/// measured from the frames alone by `skelsim analyze`: every foot's slip under 1% of the
/// stride, nothing below the ground by more than 1 mm (at the metre scale), no angle past
/// its range, and the body forward by the steps' length within 5%. The two scales make the
/// same walk, up to the scale: lengths are relative to the legs.
#[test]
fn an_imported_cmu_figure_walks_the_same_at_any_scale() {
    const CMU: f64 = 0.056444;
    let mut walks = Vec::new();
    for scale in [CMU, 1.0] {
        let dir = tempfile::tempdir().unwrap();
        let skel = import_cmu(dir.path(), scale);
        let out = dir.path().join("walk.json");
        let frames = walk(&skel, &["--strict"], &out);
        // The ground: the lowest joint at rest (the top node aside), the toes.
        let ground = frames.frames[0].positions[1..]
            .iter()
            .map(|p| p[1])
            .fold(f64::INFINITY, f64::min);
        let a = analysis(&out, &skel, ground);
        let q = &a["quality"];
        let stride = a["spatiotemporal"]["stride_length"].as_f64().unwrap();
        assert!(stride > 0.5 * 0.88 * scale / CMU, "stride {stride}");
        let slip = q["slip"]["max_percent_of_stride"].as_f64().unwrap();
        assert!(slip < 1.0, "slip {slip}% of the stride");
        let depth = q["penetration"]["depth"].as_f64().unwrap();
        assert!(depth < 1e-3 * scale / CMU, "{depth} below the ground");
        assert_eq!(q["limits"]["count"].as_u64(), Some(0), "{}", q["limits"]);
        assert_eq!(a["feet"].as_array().unwrap().len(), 2);
        // 8 steps of half a stride each.
        let body = |f: usize| frames.frames[f].positions[0][2];
        let progress = body(frames.frames.len() - 1) - body(0);
        let planned = 8.0 * stride / 2.0;
        assert!(
            (progress / planned - 1.0).abs() < 0.05,
            "forward {progress} of {planned}"
        );
        walks.push((scale, frames));
    }
    let (metres, units) = (&walks[0].1, &walks[1].1);
    let same = |n: &str| n.to_string();
    let mut scaled = units.clone();
    for f in &mut scaled.frames {
        for p in &mut f.positions {
            *p = p.map(|c| c * CMU);
        }
    }
    let worst = largest_difference(metres, &scaled, &same);
    assert!(worst < 1e-6, "the walks differ by {worst} m once scaled");
}
