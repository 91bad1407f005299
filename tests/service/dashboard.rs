//! The dashboard's routes over HTTP: `/` and `/assets/...` from an asset directory made
//! here (precompressed twins chosen from `Accept-Encoding`, cache policy per directory,
//! revalidation, no escape from the directory), the installation page when the directory
//! is missing, and `GET /v1/course-pairs`. The page itself is tested in a real browser by
//! `web/test/dashboard.test.mjs`.

use super::util::{MAP3_GOAL, MAP3_START, TestServer, problem};
use panda_planner::config::ServeConfig;
use serde_json::Value;
use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

const IMMUTABLE: &str = "public, max-age=31536000, immutable";

/// A fresh directory under the system's temporary directory, removed on drop.
struct TempDir(PathBuf);

impl TempDir {
    fn new() -> Self {
        static NEXT: AtomicUsize = AtomicUsize::new(0);
        let path = std::env::temp_dir().join(format!(
            "panda-planner-dashboard-test-{}-{}",
            std::process::id(),
            NEXT.fetch_add(1, Ordering::Relaxed)
        ));
        std::fs::create_dir_all(&path).unwrap();
        TempDir(path)
    }

    fn write(&self, relative: &str, contents: &str) {
        let path = self.0.join(relative);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(path, contents).unwrap();
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// An installed layout in `root/assets`: the page and one file per directory, some with
/// compressed twins (their contents say which twin was served).
fn installed(root: &TempDir) -> PathBuf {
    for (file, contents) in [
        (
            "assets/index.html",
            "<!doctype html><title>dashboard</title>",
        ),
        ("assets/index.html.gz", "gzip twin of index.html"),
        ("assets/index.html.br", "brotli twin of index.html"),
        ("assets/app/main.js", "export const page = 1;"),
        ("assets/app/main.js.gz", "gzip twin of main.js"),
        ("assets/vendor/three@1.2.3/three.module.js", "export {};"),
        (
            "assets/vendor/three@1.2.3/three.module.js.br",
            "brotli twin of three",
        ),
        (
            "assets/robot/arm@4.5.6/panda.urdf",
            "<robot name=\"panda\"/>",
        ),
        ("secret.txt", "outside the asset directory"),
    ] {
        root.write(file, contents);
    }
    root.0.join("assets")
}

async fn server_with_assets(dir: &Path) -> TestServer {
    let mut config = ServeConfig::for_tests();
    config.assets_dir = dir.to_path_buf();
    TestServer::with_config(config).await
}

async fn get_encoded(server: &TestServer, path: &str, accept: &str) -> reqwest::Response {
    server
        .client
        .get(server.url(path))
        .header("accept-encoding", accept)
        .send()
        .await
        .unwrap()
}

fn header<'a>(response: &'a reqwest::Response, name: &str) -> Option<&'a str> {
    response.headers().get(name).map(|v| v.to_str().unwrap())
}

#[tokio::test(flavor = "multi_thread")]
async fn the_page_is_served_in_the_encoding_the_client_accepts_and_revalidated() {
    let root = TempDir::new();
    let server = server_with_assets(&installed(&root)).await;
    for (accept, encoding, body) in [
        ("br, gzip", Some("br"), "brotli twin of index.html"),
        ("gzip", Some("gzip"), "gzip twin of index.html"),
        ("identity", None, "<!doctype html><title>dashboard</title>"),
    ] {
        let response = get_encoded(&server, "/", accept).await;
        assert_eq!(response.status(), 200, "{accept}");
        assert_eq!(header(&response, "content-type"), Some("text/html"));
        assert_eq!(header(&response, "content-encoding"), encoding, "{accept}");
        assert_eq!(header(&response, "cache-control"), Some("no-cache"));
        assert_eq!(header(&response, "vary"), Some("accept-encoding"));
        assert_eq!(response.text().await.unwrap(), body);
    }
    let first = get_encoded(&server, "/", "gzip").await;
    let etag = header(&first, "etag").expect("an ETag").to_string();
    let again = server
        .client
        .get(server.url("/"))
        .header("accept-encoding", "gzip")
        .header("if-none-match", &etag)
        .send()
        .await
        .unwrap();
    assert_eq!(again.status(), 304, "an unchanged page is not sent again");
    assert_eq!(header(&again, "cache-control"), Some("no-cache"));
    server.stop().await;
}

#[tokio::test(flavor = "multi_thread")]
async fn assets_are_cached_by_directory_and_compressed_when_a_twin_exists() {
    let root = TempDir::new();
    let server = server_with_assets(&installed(&root)).await;
    let page_module = get_encoded(&server, "/assets/app/main.js", "gzip, br").await;
    assert_eq!(page_module.status(), 200);
    assert_eq!(
        header(&page_module, "content-type"),
        Some("text/javascript")
    );
    assert_eq!(header(&page_module, "content-encoding"), Some("gzip"));
    assert_eq!(header(&page_module, "cache-control"), Some("no-cache"));
    assert_eq!(page_module.text().await.unwrap(), "gzip twin of main.js");

    let vendored = get_encoded(&server, "/assets/vendor/three@1.2.3/three.module.js", "br").await;
    assert_eq!(header(&vendored, "content-encoding"), Some("br"));
    assert_eq!(header(&vendored, "cache-control"), Some(IMMUTABLE));
    assert_eq!(vendored.text().await.unwrap(), "brotli twin of three");

    let without_twin = get_encoded(&server, "/assets/robot/arm@4.5.6/panda.urdf", "gzip").await;
    assert_eq!(without_twin.status(), 200);
    assert_eq!(header(&without_twin, "content-encoding"), None);
    assert_eq!(header(&without_twin, "cache-control"), Some(IMMUTABLE));
    assert_eq!(
        without_twin.text().await.unwrap(),
        "<robot name=\"panda\"/>"
    );

    let missing = server.get("/assets/vendor/three@1.2.3/nope.js").await;
    assert_eq!(
        header(&missing, "cache-control"),
        None,
        "a 404 is not cached"
    );
    let (status, body) = problem(missing).await;
    assert_eq!(status, 404);
    assert_eq!(
        body["detail"],
        "path: no file at /assets/vendor/three@1.2.3/nope.js"
    );
    let (status, _) = problem(server.get("/assets/elsewhere/main.js").await).await;
    assert_eq!(status, 404);
    let metrics = server.get("/metrics").await.text().await.unwrap();
    for counted in [
        r#"route="/assets/app/{path}",method="GET",status="200"} 1"#,
        r#"route="/assets/vendor/{path}",method="GET",status="200"} 1"#,
        r#"route="/assets/vendor/{path}",method="GET",status="404"} 1"#,
        r#"route="/assets/robot/{path}",method="GET",status="200"} 1"#,
        r#"route="unmatched",method="GET",status="404"} 1"#,
    ] {
        assert!(metrics.contains(counted), "{counted} in\n{metrics}");
    }
    server.stop().await;
}

/// `GET path` written on a raw socket, so that `..` reaches the server as sent.
fn raw_get(addr: std::net::SocketAddr, path: &str) -> String {
    let mut stream = std::net::TcpStream::connect(addr).unwrap();
    write!(
        stream,
        "GET {path} HTTP/1.1\r\nhost: localhost\r\nconnection: close\r\n\r\n"
    )
    .unwrap();
    let mut answer = String::new();
    stream.read_to_string(&mut answer).unwrap();
    answer
}

#[tokio::test(flavor = "multi_thread")]
async fn no_path_leaves_the_asset_directory() {
    let root = TempDir::new();
    let server = server_with_assets(&installed(&root)).await;
    let addr = server.addr;
    for path in [
        "/assets/app/../../secret.txt",
        "/assets/app/%2e%2e/%2e%2e/secret.txt",
        "/assets/app/..%2f..%2fsecret.txt",
    ] {
        let answer = tokio::task::spawn_blocking(move || raw_get(addr, path))
            .await
            .unwrap();
        assert!(answer.starts_with("HTTP/1.1 404"), "{path}: {answer}");
        assert!(!answer.contains("outside the asset directory"), "{path}");
    }
    server.stop().await;
}

#[tokio::test(flavor = "multi_thread")]
async fn without_assets_the_page_names_the_install_command_and_the_api_works() {
    let root = TempDir::new();
    let missing = root.0.join("not-installed");
    let server = server_with_assets(&missing).await;
    let page = server.get("/").await;
    assert_eq!(page.status(), 200);
    assert_eq!(
        header(&page, "content-type"),
        Some("text/html; charset=utf-8")
    );
    let text = page.text().await.unwrap();
    assert!(text.contains("bash scripts/dashboard-assets.sh"), "{text}");
    assert!(text.contains(&missing.display().to_string()), "{text}");
    let (status, _) = problem(server.get("/assets/app/main.js").await).await;
    assert_eq!(status, 404);
    assert_eq!(server.get("/v1/maps").await.status(), 200);
    server.plan_ok(&super::util::map3_request()).await;
    server.stop().await;
}

#[tokio::test(flavor = "multi_thread")]
async fn course_pairs_are_listed_with_their_maps() {
    let server = TestServer::start().await;
    let response = server.get("/v1/course-pairs").await;
    assert_eq!(response.status(), 200);
    assert_eq!(header(&response, "content-type"), Some("application/json"));
    let body: Value = response.json().await.unwrap();
    let pairs = body["pairs"].as_array().unwrap();
    // The course's nine, then one per lab example.
    assert_eq!(pairs.len(), 9 + 3);
    let map3 = pairs.iter().find(|p| p["name"] == "map3-demo").unwrap();
    assert_eq!(map3["map"], "map3");
    assert_eq!(map3["start"], serde_json::json!(MAP3_START));
    assert_eq!(map3["goal"], serde_json::json!(MAP3_GOAL));
    assert!(
        map3["source"]
            .as_str()
            .unwrap()
            .contains("planning_demo.py")
    );
    let maps: Value = server.get("/v1/maps").await.json().await.unwrap();
    let names: Vec<&Value> = maps["maps"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| &m["name"])
        .collect();
    for pair in pairs {
        assert!(names.contains(&&pair["map"]), "{pair} names a built-in map");
    }
    server.stop().await;
}
