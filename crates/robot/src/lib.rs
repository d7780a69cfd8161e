//! The robot workcell (see issue 7).
