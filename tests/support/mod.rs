//! Helpers shared by the library's integration tests: (`models`) models the
//! solver tests share. Each test crate uses some of them, hence the
//! `dead_code` allowance. (The command's tests, which run the `spanrod`
//! binary, are `cli/tests/`.)
#![allow(dead_code)]

pub mod models;
