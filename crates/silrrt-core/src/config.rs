//! A robot configuration: a small fixed-size vector of coordinates.
//!
//! Configurations are `Copy` and live on the stack, so the tree loop never
//! allocates for them. Every robot in this project has at most
//! [`MAX_DIMS`] coordinates (the snake has 5).

use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// The largest configuration dimension of any robot (the 5-DoF snake).
pub const MAX_DIMS: usize = 5;

/// A point in a robot's configuration space.
#[derive(Clone, Copy, PartialEq)]
pub struct Config {
    coords: [f64; MAX_DIMS],
    dims: u8,
}

impl Config {
    /// Builds a configuration from a slice of at most [`MAX_DIMS`] coordinates.
    ///
    /// Returns `None` when the slice is empty or too long.
    pub fn from_slice(values: &[f64]) -> Option<Self> {
        if values.is_empty() || values.len() > MAX_DIMS {
            return None;
        }
        let mut coords = [0.0; MAX_DIMS];
        coords[..values.len()].copy_from_slice(values);
        Some(Self {
            coords,
            dims: values.len() as u8,
        })
    }

    /// A configuration of `dims` zeros.
    pub fn zeros(dims: usize) -> Self {
        assert!((1..=MAX_DIMS).contains(&dims), "dims out of range");
        Self {
            coords: [0.0; MAX_DIMS],
            dims: dims as u8,
        }
    }

    /// The number of coordinates.
    pub fn dims(&self) -> usize {
        self.dims as usize
    }

    /// The coordinates as a slice.
    pub fn as_slice(&self) -> &[f64] {
        &self.coords[..self.dims as usize]
    }

    /// All [`MAX_DIMS`] slots, for fixed-size loops over the first `dims`
    /// (the slots past them hold no coordinate).
    #[inline]
    pub fn slots(&self) -> &[f64; MAX_DIMS] {
        &self.coords
    }

    /// The coordinates as a mutable slice.
    pub fn as_mut_slice(&mut self) -> &mut [f64] {
        &mut self.coords[..self.dims as usize]
    }

    /// The coordinates as an owned vector (for serialisation and display).
    pub fn to_vec(&self) -> Vec<f64> {
        self.as_slice().to_vec()
    }

    /// Whether every coordinate is finite.
    pub fn is_finite(&self) -> bool {
        self.as_slice().iter().all(|v| v.is_finite())
    }
}

impl std::ops::Index<usize> for Config {
    type Output = f64;
    fn index(&self, i: usize) -> &f64 {
        &self.as_slice()[i]
    }
}

impl std::ops::IndexMut<usize> for Config {
    fn index_mut(&mut self, i: usize) -> &mut f64 {
        &mut self.as_mut_slice()[i]
    }
}

impl std::fmt::Debug for Config {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_list().entries(self.as_slice()).finish()
    }
}

impl Serialize for Config {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.as_slice().serialize(s)
    }
}

impl<'de> Deserialize<'de> for Config {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let v = Vec::<f64>::deserialize(d)?;
        Config::from_slice(&v).ok_or_else(|| {
            serde::de::Error::custom(format!(
                "a configuration has 1 to {MAX_DIMS} numbers, got {}",
                v.len()
            ))
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn from_slice_rejects_empty_and_long() {
        assert!(Config::from_slice(&[]).is_none());
        assert!(Config::from_slice(&[0.0; 6]).is_none());
        let c = Config::from_slice(&[1.0, 2.0]).unwrap();
        assert_eq!(c.dims(), 2);
        assert_eq!(c.as_slice(), &[1.0, 2.0]);
    }

    #[test]
    fn serde_round_trip() {
        let c = Config::from_slice(&[1.5, -2.0, 0.25]).unwrap();
        let s = serde_json::to_string(&c).unwrap();
        assert_eq!(s, "[1.5,-2.0,0.25]");
        let back: Config = serde_json::from_str(&s).unwrap();
        assert_eq!(back, c);
    }
}
