//! Reading back the JSON objects scalecert writes (shard parts): each accessor names the
//! field it found missing or mistyped.

use serde_json::Value;

/// The fields of one JSON object.
#[derive(Clone, Copy)]
pub(crate) struct Fields<'a>(pub &'a Value);

impl<'a> Fields<'a> {
    pub fn get(self, k: &str) -> Result<&'a Value, String> {
        self.0.get(k).ok_or_else(|| format!("missing field `{k}`"))
    }

    pub fn text(self, k: &str) -> Result<String, String> {
        self.get(k)?
            .as_str()
            .map(str::to_string)
            .ok_or_else(|| format!("`{k}` must be a string"))
    }

    pub fn count(self, k: &str) -> Result<usize, String> {
        as_count(self.get(k)?).ok_or_else(|| format!("`{k}` must be a non-negative integer"))
    }

    pub fn flag(self, k: &str) -> Result<bool, String> {
        self.get(k)?
            .as_bool()
            .ok_or_else(|| format!("`{k}` must be true or false"))
    }

    pub fn array(self, k: &str) -> Result<&'a Vec<Value>, String> {
        self.get(k)?
            .as_array()
            .ok_or_else(|| format!("`{k}` must be an array"))
    }

    /// An array of non-negative integers.
    pub fn counts(self, k: &str) -> Result<Vec<usize>, String> {
        self.array(k)?
            .iter()
            .map(|x| as_count(x).ok_or_else(|| format!("`{k}` must hold non-negative integers")))
            .collect()
    }
}

fn as_count(v: &Value) -> Option<usize> {
    v.as_u64().and_then(|x| usize::try_from(x).ok())
}
