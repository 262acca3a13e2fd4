//! The JSON reports the lab writes (bench.json, tradeoff.json and the
//! sweeps'): each begins with its layout's version and waterline's.

use waterline::output::WATERLINE_VERSION;
use waterline::{Error, Result};

/// A JSON document as waterline writes it: `schema_version` (the version of
/// the file's layout, see docs/tradeoff.md, "The JSON files") and `waterline_version`
/// first, then the report's own keys.
#[derive(serde::Serialize)]
struct Versioned<'a, T: serde::Serialize> {
    schema_version: u32,
    waterline_version: &'static str,
    #[serde(flatten)]
    report: &'a T,
}

/// `report` as a JSON document (pretty-printed) whose top level begins
/// with `schema_version` and `waterline_version`. `file` names it in an error.
pub fn versioned_json<T: serde::Serialize>(file: &str, schema_version: u32, report: &T) -> Result<String> {
    let document = Versioned { schema_version, waterline_version: WATERLINE_VERSION, report };
    serde_json::to_string_pretty(&document).map_err(|e| Error::InvalidParameter(format!("{file}: {e}")))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(serde::Serialize)]
    struct Report {
        scene: &'static str,
        frames: usize,
        methods: std::collections::BTreeMap<&'static str, f64>,
    }

    #[test]
    fn versioned_json_puts_the_versions_first_and_keeps_the_report() {
        let report = Report { scene: "harbor", frames: 4, methods: [("dbs", 1.5)].into_iter().collect() };
        let text = versioned_json("report.json", 3, &report).expect("serialises");
        let head =
            format!("{{\n  \"schema_version\": 3,\n  \"waterline_version\": \"{WATERLINE_VERSION}\",\n  \"scene\"");
        assert!(text.starts_with(&head), "{text}");
        let value: serde_json::Value = serde_json::from_str(&text).expect("parses back");
        assert_eq!(value["schema_version"], 3);
        assert_eq!(value["waterline_version"], env!("CARGO_PKG_VERSION"));
        assert_eq!(value["frames"], 4);
        assert_eq!(value["methods"]["dbs"], 1.5);
        assert_eq!(value.as_object().map(|o| o.len()), Some(5));
    }
}
