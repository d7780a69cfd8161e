//! The digital twin (see issue 3).
