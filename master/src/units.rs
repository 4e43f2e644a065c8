//! Values with units ("45 kt", "150 deg", "4.9 m") converted to the SI unit
//! of the variable they are for.

use crate::fmi::ModelDescription;

/// Units every FMU is assumed to understand even when its model
/// description declares no display units: (name, SI unit, factor to SI).
const BUILTIN: &[(&str, &str, f64)] = &[
    ("deg", "rad", std::f64::consts::PI / 180.0),
    ("kt", "m/s", 0.514_444_444_444_444_5),
    ("knot", "m/s", 0.514_444_444_444_444_5),
    ("km/h", "m/s", 1.0 / 3.6),
    ("kN", "N", 1e3),
    ("MN", "N", 1e6),
    ("kN.m", "N.m", 1e3),
    ("kNm", "N.m", 1e3),
    ("MN.m", "N.m", 1e6),
    ("kW", "W", 1e3),
    ("MW", "W", 1e6),
    ("t", "kg", 1e3),
    ("km", "m", 1e3),
    ("cm", "m", 1e-2),
    ("mm", "m", 1e-3),
    ("min", "s", 60.0),
    ("h", "s", 3600.0),
    ("%", "1", 0.01),
];

/// Split "45 kt" into (45, Some("kt")); a bare number has no unit.
pub fn split(text: &str) -> Result<(f64, Option<String>), String> {
    let t = text.trim();
    if let Ok(x) = t.parse::<f64>() {
        return Ok((x, None));
    }
    let (num, unit) = match t.find(|c: char| c.is_whitespace()) {
        Some(i) => (&t[..i], t[i..].trim()),
        None => {
            // "45kt"
            let i = t
                .find(|c: char| !(c.is_ascii_digit() || matches!(c, '.' | '-' | '+' | 'e' | 'E')))
                .unwrap_or(t.len());
            (&t[..i], &t[i..])
        }
    };
    let x: f64 = num.parse().map_err(|_| {
        format!("\"{text}\" is not a number with an optional unit (e.g. \"45 kt\")")
    })?;
    Ok((
        x,
        if unit.is_empty() {
            None
        } else {
            Some(unit.to_string())
        },
    ))
}

/// Convert `x` in `unit` to the SI unit `si` of a variable, using the
/// model description's display units first, then the built-in table.
pub fn to_si(x: f64, unit: &str, si: Option<&str>, md: &ModelDescription) -> Result<f64, String> {
    let si_name = si.unwrap_or("");
    if unit == si_name {
        return Ok(x);
    }
    if let Some(def) = si.and_then(|u| md.units.get(u)) {
        if let Some((f, o)) = def.display.get(unit) {
            // display = factor · SI + offset
            return Ok((x - o) / f);
        }
    }
    if let Some((_, base, f)) = BUILTIN.iter().find(|(n, b, _)| *n == unit && *b == si_name) {
        let _ = base;
        return Ok(x * f);
    }
    let mut allowed: Vec<String> = vec![];
    if !si_name.is_empty() {
        allowed.push(si_name.to_string());
    }
    if let Some(def) = si.and_then(|u| md.units.get(u)) {
        allowed.extend(def.display.keys().cloned());
    }
    allowed.extend(
        BUILTIN
            .iter()
            .filter(|(_, b, _)| *b == si_name)
            .map(|(n, _, _)| n.to_string()),
    );
    allowed.sort();
    allowed.dedup();
    Err(format!(
        "unit {unit} does not fit the variable's unit {}; use {}",
        if si_name.is_empty() {
            "(none)"
        } else {
            si_name
        },
        if allowed.is_empty() {
            "a plain number".to_string()
        } else {
            allowed.join(", ")
        }
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn md() -> ModelDescription {
        let xml = r#"<?xml version="1.0"?><fmiModelDescription fmiVersion="2.0" modelName="m" guid="g">
<CoSimulation modelIdentifier="m"/>
<UnitDefinitions><Unit name="m/s"><DisplayUnit name="kt" factor="1.9438444924406046"/></Unit><Unit name="m"/></UnitDefinitions>
<ModelVariables><ScalarVariable name="v" valueReference="0" causality="parameter" variability="fixed"><Real start="1" unit="m/s"/></ScalarVariable></ModelVariables>
<ModelStructure/></fmiModelDescription>"#;
        ModelDescription::parse(xml, "m").unwrap()
    }

    #[test]
    fn values_with_units() {
        let md = md();
        assert_eq!(split("45 kt").unwrap(), (45.0, Some("kt".into())));
        assert_eq!(split("4.9m").unwrap(), (4.9, Some("m".into())));
        assert_eq!(split("-3").unwrap(), (-3.0, None));
        assert!((to_si(45.0, "kt", Some("m/s"), &md).unwrap() - 23.15).abs() < 1e-12);
        assert!(
            (to_si(150.0, "deg", Some("rad"), &md).unwrap() - 2.617_993_877_991_494).abs() < 1e-12
        );
        assert_eq!(to_si(4.9, "m", Some("m"), &md).unwrap(), 4.9);
        let e = to_si(4.9, "kt", Some("m"), &md).unwrap_err();
        assert!(
            e.contains("unit kt does not fit the variable's unit m; use") && e.contains("km"),
            "{e}"
        );
        assert!(split("fast").is_err());
    }
}
