//! The dashboard's asset directories and their paths under `/assets/`: what the dashboard
//! route serves, what the metrics label a request for an asset, and what access control
//! leaves open, in one table none of them owns.

/// Cache policy of files whose path names their version.
pub const IMMUTABLE: &str = "public, max-age=31536000, immutable";
/// Cache policy of the page's own files: store, but revalidate (ETag) before each use.
pub const REVALIDATE: &str = "no-cache";
/// One subdirectory of the asset directory, served under `/assets/<name>/`.
pub struct AssetDir {
    pub name: &'static str,
    /// Its label in the request metrics.
    pub route: &'static str,
    pub cache_policy: &'static str,
}

/// Our page modules, the third-party packages and the robot description.
pub const ASSET_DIRS: [AssetDir; 3] = [
    AssetDir {
        name: "app",
        route: "/assets/app/{path}",
        cache_policy: REVALIDATE,
    },
    AssetDir {
        name: "vendor",
        route: "/assets/vendor/{path}",
        cache_policy: IMMUTABLE,
    },
    AssetDir {
        name: "robot",
        route: "/assets/robot/{path}",
        cache_policy: IMMUTABLE,
    },
];

/// The metrics label of a request for an asset (nested services carry no `MatchedPath`).
pub fn asset_route(path: &str) -> Option<&'static str> {
    let rest = path.strip_prefix("/assets/")?;
    ASSET_DIRS
        .iter()
        .find(|asset| {
            rest.strip_prefix(asset.name)
                .is_some_and(|tail| tail.starts_with('/'))
        })
        .map(|asset| asset.route)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn asset_requests_are_labelled_by_directory() {
        assert_eq!(
            asset_route("/assets/vendor/three@1/a.js"),
            Some("/assets/vendor/{path}")
        );
        assert_eq!(
            asset_route("/assets/app/main.js"),
            Some("/assets/app/{path}")
        );
        assert_eq!(asset_route("/assets/application/x"), None);
        assert_eq!(asset_route("/assets/robot"), None);
        assert_eq!(asset_route("/v1/robot"), None);
    }
}
