// Runs tests/mpy/host.py on MicroPython (WebAssembly) with the core package's files.
// usage: node run.mjs PACKAGE_DIR CORE_DIR HOST_PY
import fs from "node:fs";
import path from "node:path";
import { pathToFileURL } from "node:url";

const [pkgDir, coreDir, hostPy] = process.argv.slice(2);
const { loadMicroPython } = await import(pathToFileURL(path.join(pkgDir, "micropython.mjs")).href);
let out = "";
const mp = await loadMicroPython({ stdout: (s) => { out += s + "\n"; }, heapsize: 64 * 1024 * 1024 });
try { mp.FS.mkdir("/lib"); } catch (e) { /* already there */ }
mp.FS.mkdir("/lib/conro");
mp.FS.mkdir("/lib/conro/core");
mp.FS.writeFile("/lib/conro/__init__.py", "");
for (const name of fs.readdirSync(coreDir)) {
  if (name.endsWith(".py")) {
    mp.FS.writeFile("/lib/conro/core/" + name, fs.readFileSync(path.join(coreDir, name), "utf8"));
  }
}
try {
  mp.runPython("import sys\nprint(sys.implementation.name)\n" + fs.readFileSync(hostPy, "utf8"));
} catch (e) {
  process.stdout.write(out);
  console.error(String(e));
  process.exit(1);
}
process.stdout.write(out);
