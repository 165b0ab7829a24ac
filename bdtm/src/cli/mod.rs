//! The subcommands of `bdtm`, one module each, with the arguments and the file handling they
//! share.

pub(crate) mod args;
pub(crate) mod chart;
pub(crate) mod fit;
pub(crate) mod output;
pub(crate) mod risk;
pub(crate) mod run;
pub(crate) mod serve;
pub(crate) mod sweep;
