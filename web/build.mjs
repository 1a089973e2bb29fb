// Bundles the report page's script (src/main.js with uPlot and three.js) and its styles into
// OUT_DIR/report.js and OUT_DIR/report.css, which the apfc binary embeds.
//   node build.mjs OUT_DIR [NODE_MODULES_DIR [SOURCE_DIR]]
// (the build copies this script beside the node_modules that `npm ci` made, and names the source)
import { build } from "esbuild";
import { readFileSync, writeFileSync, mkdirSync } from "node:fs";
import { dirname, join, resolve } from "node:path";
import { fileURLToPath } from "node:url";

const here = dirname(fileURLToPath(import.meta.url));
const out = resolve(process.argv[2] || join(here, "dist"));
const modules = resolve(process.argv[3] || join(here, "node_modules"));
const src = resolve(process.argv[4] || join(here, "src"));
mkdirSync(out, { recursive: true });

await build({
  entryPoints: [join(src, "main.js")],
  bundle: true,
  minify: true,
  format: "iife",
  target: "es2020",
  legalComments: "inline",
  nodePaths: [modules],
  outfile: join(out, "report.js"),
  logLevel: "warning",
});
const css =
  readFileSync(join(modules, "uplot", "dist", "uPlot.min.css"), "utf8") +
  "\n" +
  readFileSync(join(src, "report.css"), "utf8");
writeFileSync(join(out, "report.css"), css);
