//! Semantic classes and the map from a file's class codes or names to them.

use std::collections::BTreeMap;

/// The semantic classes the pipeline distinguishes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[repr(u8)]
pub enum Class {
    Ceiling,
    Floor,
    Wall,
    /// Furniture and everything else inside a room (the thesis's "furniture").
    Clutter,
    Door,
    Window,
    Beam,
    Column,
    /// A code the class map does not know.
    Other,
}

impl Class {
    pub const ALL: [Class; 9] = [
        Class::Ceiling,
        Class::Floor,
        Class::Wall,
        Class::Clutter,
        Class::Door,
        Class::Window,
        Class::Beam,
        Class::Column,
        Class::Other,
    ];

    /// Parses a class name as segmentation tools write them (`walls`, `furniture`, `board`, ...).
    pub fn from_name(name: &str) -> Option<Class> {
        let n = name.trim().to_ascii_lowercase();
        let n = n.trim_end_matches('s');
        Some(match n {
            "ceiling" | "roof" => Class::Ceiling,
            "floor" | "ground" => Class::Floor,
            "wall" => Class::Wall,
            "furniture" | "clutter" | "table" | "chair" | "sofa" | "bookcase" | "board"
            | "object" => Class::Clutter,
            "door" => Class::Door,
            "window" => Class::Window,
            "beam" => Class::Beam,
            "column" => Class::Column,
            "other" | "unknown" | "stair" => Class::Other,
            _ => return None,
        })
    }

    pub fn name(self) -> &'static str {
        match self {
            Class::Ceiling => "ceiling",
            Class::Floor => "floor",
            Class::Wall => "wall",
            Class::Clutter => "clutter",
            Class::Door => "door",
            Class::Window => "window",
            Class::Beam => "beam",
            Class::Column => "column",
            Class::Other => "other",
        }
    }
}

/// Maps a file's integer class codes (and class names) to [`Class`].
#[derive(Debug, Clone, PartialEq)]
pub struct ClassMap {
    codes: BTreeMap<i64, Class>,
}

impl Default for ClassMap {
    fn default() -> Self {
        ClassMap::thesis()
    }
}

impl ClassMap {
    /// The thesis's codes (Table 3.1): 0 ceiling, 1 floor, 2 furniture, 3 wall.
    pub fn thesis() -> ClassMap {
        let mut codes = BTreeMap::new();
        codes.insert(0, Class::Ceiling);
        codes.insert(1, Class::Floor);
        codes.insert(2, Class::Clutter);
        codes.insert(3, Class::Wall);
        ClassMap { codes }
    }

    /// Parses `wall=3,floor=1,ceiling=0,clutter=2` (several codes may map to one class:
    /// `clutter=2,clutter=7`). Codes not named stay unknown ([`Class::Other`]).
    ///
    /// ```
    /// use spacewise_cloud::{Class, ClassMap};
    /// let m = ClassMap::parse("wall=6,floor=2,ceiling=7,clutter=1").unwrap();
    /// assert_eq!(m.class_of_code(6), Class::Wall);
    /// assert_eq!(m.class_of_code(0), Class::Other);
    /// ```
    pub fn parse(spec: &str) -> Result<ClassMap, String> {
        let mut codes = BTreeMap::new();
        for part in spec.split(',').map(str::trim).filter(|p| !p.is_empty()) {
            let (name, code) = part
                .split_once('=')
                .ok_or_else(|| format!("class mapping {part:?} is not name=code"))?;
            let class = Class::from_name(name).ok_or_else(|| {
                format!("unknown class name {name:?}: use ceiling, floor, wall, clutter, door, window, beam, column or other")
            })?;
            let code: i64 = code
                .trim()
                .parse()
                .map_err(|_| format!("class code {code:?} for {name} is not an integer"))?;
            codes.insert(code, class);
        }
        if !codes.values().any(|c| *c == Class::Wall) {
            return Err(format!("class mapping {spec:?} names no wall code"));
        }
        Ok(ClassMap { codes })
    }

    pub fn class_of_code(&self, code: i64) -> Class {
        self.codes.get(&code).copied().unwrap_or(Class::Other)
    }

    /// A token as found in a file: an integer code, or a class name.
    pub fn class_of_token(&self, token: &str) -> Option<Class> {
        let t = token.trim();
        if let Ok(v) = t.parse::<i64>() {
            return Some(self.class_of_code(v));
        }
        if let Ok(v) = t.parse::<f64>() {
            if v.fract() == 0.0 {
                return Some(self.class_of_code(v as i64));
            }
            return None;
        }
        Class::from_name(t)
    }

    /// Whether `code` is mapped at all.
    pub fn knows(&self, code: i64) -> bool {
        self.codes.contains_key(&code)
    }

    /// The code of a class (the first one, if several map to it).
    pub fn code_of(&self, class: Class) -> Option<i64> {
        self.codes
            .iter()
            .find(|(_, c)| **c == class)
            .map(|(k, _)| *k)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_and_codes() {
        let m = ClassMap::thesis();
        assert_eq!(m.class_of_token("3"), Some(Class::Wall));
        assert_eq!(m.class_of_token("walls"), Some(Class::Wall));
        assert_eq!(m.class_of_token("furniture"), Some(Class::Clutter));
        assert_eq!(m.class_of_token("9"), Some(Class::Other));
        assert_eq!(m.class_of_token("banana"), None);
        assert!(
            ClassMap::parse("floor=1").is_err(),
            "a map without walls is useless"
        );
        assert!(ClassMap::parse("wal=3").is_err());
    }
}
