// dist/ and src/gen/ are kept in the repository (a machine without npm still builds waked with
// its page): they must be what the build makes of the sources, or a change to src/ or to
// proto/wake/v1/stream.proto would ship without reaching the page.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const web = join(dirname(fileURLToPath(import.meta.url)), '..');

test('dist/ and src/gen/ are what build.mjs makes of the sources', () => {
    const run = spawnSync(process.execPath, [join(web, 'build.mjs'), '--check'], { encoding: 'utf8' });
    assert.equal(run.status, 0, `${run.stderr}run \`node build.mjs\` in web/ and keep what it writes`);
});
