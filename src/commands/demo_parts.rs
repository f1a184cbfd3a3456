//! The demo's later parts (validation, optimizer, schedule, replay, index page), kept apart so
//! that each grows with its issue.

use std::path::Path;

/// 5. `polyroll validate --quick` (lands with the validation issue).
pub fn validation(_out: &Path, summary: &mut Vec<(String, String)>) -> anyhow::Result<()> {
    println!("\n5. validation against closed forms: see `polyroll validate` (pending)");
    summary.push(("validation".into(), "pending".into()));
    Ok(())
}

/// 6. A short optimizer run (lands with the optimize issue).
pub fn optimizer(_out: &Path, _summary: &mut Vec<(String, String)>) -> anyhow::Result<()> {
    let _ = crate::plots::history_svg;
    Ok(())
}

/// 7. The AX-12+ schedule for the prototype (lands with the hardware issue).
pub fn schedule(_out: &Path, summary: &mut Vec<(String, String)>) -> anyhow::Result<()> {
    println!("\n6. AX-12+ schedule for the prototype: see `polyroll schedule` (pending)");
    summary.push(("AX-12+ schedule".into(), "pending".into()));
    Ok(())
}

/// The 3D replay of a rollout: `{file}_replay.html`.
pub fn replay(
    out: &Path,
    file: &str,
    name: &str,
    robot: &polyroll_model::Robot,
    rollout: &polyroll_model::rollout::Rollout,
) -> anyhow::Result<()> {
    let scene =
        crate::replay::scene_from_rollout(robot, &rollout.trajectory, format!("demo: {name}"));
    std::fs::write(
        out.join(format!("{file}_replay.html")),
        crate::replay::replay_html(&scene),
    )?;
    Ok(())
}

/// index.html linking every file of the report folder.
pub fn index(out: &Path, summary: &[(String, String)]) -> anyhow::Result<()> {
    let mut files: Vec<String> = std::fs::read_dir(out)?
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n != "index.html")
        .collect();
    files.sort();
    let esc = |s: &str| {
        s.replace('&', "&amp;")
            .replace('<', "&lt;")
            .replace('>', "&gt;")
    };
    let mut html = String::from(
        "<!doctype html><meta charset=utf-8><title>polyroll demo</title>\
         <style>body{font-family:sans-serif;max-width:60em;margin:2em auto}td{padding:2px 8px}\
         img{max-width:100%;border:1px solid #ccc;margin:8px 0}</style><h1>polyroll demo</h1><table>",
    );
    for (k, v) in summary {
        html.push_str(&format!("<tr><td>{}</td><td>{}</td></tr>", esc(k), esc(v)));
    }
    html.push_str("</table><h2>Files</h2><ul>");
    for f in &files {
        html.push_str(&format!("<li><a href=\"{0}\">{0}</a></li>", esc(f)));
    }
    html.push_str("</ul>");
    for f in files.iter().filter(|f| f.ends_with(".svg")) {
        html.push_str(&format!("<h3>{0}</h3><img src=\"{0}\">", esc(f)));
    }
    std::fs::write(out.join("index.html"), html)?;
    Ok(())
}
