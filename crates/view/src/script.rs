//! The input scripts of `waterline view --script`: key presses, resizes and
//! mouse looks at given frames, one a line.

use std::path::Path;

use winit::keyboard::KeyCode;

use waterline::error::{Error, Result};

/// An input a script gives at a frame (0-based), before that frame is drawn.
#[derive(Clone, Debug, PartialEq)]
pub struct ScriptEvent {
    pub frame: usize,
    pub action: ScriptAction,
}

#[derive(Clone, Debug, PartialEq)]
pub enum ScriptAction {
    /// A key goes down (`pressed`) or up.
    Key { code: KeyCode, pressed: bool },
    /// The window asks to be this size.
    Resize([u32; 2]),
    /// The mouse moves with a button held, by (dx, dy) pixels.
    Look(f64, f64),
}

/// Reads a script: one event a line, `FRAME key NAME [down|up]` (a press and
/// release when neither is given), `FRAME resize WxH` or `FRAME look DX DY`;
/// `#` starts a comment. Key names are winit's (`KeyW`, `Tab`, `Digit2`,
/// `ShiftLeft`, `Space`, `F12`, ...).
pub fn parse_script(path: &Path, text: &str) -> Result<Vec<ScriptEvent>> {
    let mut events = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let line = line.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let bad = |what: &str| Error::input(path, format!("line {}: {what}: '{line}'", n + 1));
        let words: Vec<&str> = line.split_whitespace().collect();
        let frame: usize = words[0].parse().map_err(|_| bad("not a frame number"))?;
        match words.get(1).copied() {
            Some("key") => {
                let name = words.get(2).ok_or_else(|| bad("a key needs a name"))?;
                let code = key_code(name).ok_or_else(|| bad("unknown key"))?;
                match words.get(3).copied() {
                    Some("down") => {
                        events.push(ScriptEvent { frame, action: ScriptAction::Key { code, pressed: true } })
                    }
                    Some("up") => {
                        events.push(ScriptEvent { frame, action: ScriptAction::Key { code, pressed: false } })
                    }
                    None => {
                        events.push(ScriptEvent { frame, action: ScriptAction::Key { code, pressed: true } });
                        events.push(ScriptEvent { frame, action: ScriptAction::Key { code, pressed: false } });
                    }
                    Some(_) => return Err(bad("a key goes 'down' or 'up'")),
                }
            }
            Some("resize") => {
                let size = words.get(2).and_then(|s| s.split_once('x'));
                let size = size
                    .and_then(|(w, h)| Some([w.parse::<u32>().ok()?, h.parse::<u32>().ok()?]))
                    .filter(|s| s[0] > 0 && s[1] > 0 && s[0] <= 16384 && s[1] <= 16384)
                    .ok_or_else(|| bad("a size is WxH, 1..16384 a side"))?;
                events.push(ScriptEvent { frame, action: ScriptAction::Resize(size) });
            }
            Some("look") => {
                let number = |i: usize| words.get(i).and_then(|w| w.parse::<f64>().ok()).filter(|v| v.is_finite());
                let (dx, dy) = number(2).zip(number(3)).ok_or_else(|| bad("look takes DX DY in pixels"))?;
                events.push(ScriptEvent { frame, action: ScriptAction::Look(dx, dy) });
            }
            _ => return Err(bad("an event is 'key', 'resize' or 'look'")),
        }
    }
    Ok(events)
}

fn key_code(name: &str) -> Option<KeyCode> {
    Some(match name {
        "KeyW" => KeyCode::KeyW,
        "KeyA" => KeyCode::KeyA,
        "KeyS" => KeyCode::KeyS,
        "KeyD" => KeyCode::KeyD,
        "KeyQ" => KeyCode::KeyQ,
        "KeyE" => KeyCode::KeyE,
        "KeyP" => KeyCode::KeyP,
        "KeyC" => KeyCode::KeyC,
        "KeyF" => KeyCode::KeyF,
        "Tab" => KeyCode::Tab,
        "Space" => KeyCode::Space,
        "ShiftLeft" => KeyCode::ShiftLeft,
        "ShiftRight" => KeyCode::ShiftRight,
        "F12" => KeyCode::F12,
        "Escape" => KeyCode::Escape,
        "Digit0" => KeyCode::Digit0,
        "Digit1" => KeyCode::Digit1,
        "Digit2" => KeyCode::Digit2,
        "Digit3" => KeyCode::Digit3,
        "Digit4" => KeyCode::Digit4,
        "Digit5" => KeyCode::Digit5,
        "Digit6" => KeyCode::Digit6,
        "Digit7" => KeyCode::Digit7,
        "Digit8" => KeyCode::Digit8,
        "Digit9" => KeyCode::Digit9,
        _ => return None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scripts_parse_and_bad_lines_name_their_line() {
        let path = Path::new("script.txt");
        let events = parse_script(
            path,
            "# a comment\n5 key Tab\n6 key KeyW down\n9 key KeyW up\n10 resize 320x200\n12 look 10 -4\n",
        )
        .expect("a script");
        assert_eq!(events.len(), 6, "{events:?}");
        assert_eq!(
            events[0],
            ScriptEvent { frame: 5, action: ScriptAction::Key { code: KeyCode::Tab, pressed: true } }
        );
        assert_eq!(events[4], ScriptEvent { frame: 10, action: ScriptAction::Resize([320, 200]) });
        assert_eq!(events[5], ScriptEvent { frame: 12, action: ScriptAction::Look(10.0, -4.0) });
        for (text, fragment) in [
            ("x key Tab", "line 1: not a frame number"),
            ("\n3 key Nope", "line 2: unknown key"),
            ("3 resize 0x4", "a size is WxH"),
            ("3 jump", "an event is"),
            ("3 look 1 NaN", "look takes"),
        ] {
            let message = parse_script(path, text).expect_err(text).to_string();
            assert!(message.contains("script.txt") && message.contains(fragment), "{text}: {message}");
        }
    }
}
