// Builds the browser viewer into dist/ (index.html, assets/viewer.js, assets/viewer.css), the
// files waked serves, from src/ and proto/wake/v1/stream.proto.
//
// dist/ is kept in the repository so that a machine without npm still builds the daemon with
// its viewer; the build is deterministic (same inputs, same bytes: no dates, no absolute
// paths, no hashes) so that rebuilding leaves the tree as it was. `node build.mjs --check`
// builds in memory and fails if any output differs from what is on disk.
//
// The schema comes from the .proto the C++ side compiles: protobufjs's own generator (pbjs of
// protobufjs-cli) turns it into static code in src/gen/, which runs on protobufjs/minimal.
// Static, rather than a JSON descriptor loaded with protobufjs/light: light generates its
// encoders and decoders at run time with Function(), which the Content-Security-Policy waked
// sends (script-src 'self', no 'unsafe-eval') forbids; static code needs no eval.

import { readFileSync, writeFileSync, mkdirSync, existsSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { createRequire } from 'node:module';
import * as esbuild from 'esbuild';

const { pbjs } = createRequire(import.meta.url)('protobufjs-cli');

const web = dirname(fileURLToPath(import.meta.url));
const protoFile = join(web, '..', 'proto', 'wake', 'v1', 'stream.proto');
const check = process.argv.includes('--check');

/// stream.proto as an ES module of static code: every message's class with create, encode,
/// decode (and their delimited forms), fromObject and toObject; field names in lowerCamelCase.
function staticModule() {
    const args = ['--target', 'static-module', '--wrap', 'esm',
        '--dependency', 'protobufjs/minimal.js', '--no-comments', '--no-verify', '--no-typeurl',
        protoFile];
    return new Promise((resolve, reject) => {
        pbjs.main(args, (err, output) => (err ? reject(err) : resolve(
            '// Written by web/build.mjs from proto/wake/v1/stream.proto with protobufjs-cli\'s pbjs;\n' +
            '// do not edit: run `node build.mjs` in web/ after changing the .proto.\n' + output)));
    });
}

const license = readFileSync(join(web, 'node_modules', 'protobufjs', 'LICENSE'), 'utf8')
    .replaceAll('*/', '* /');

async function bundle(generated) {
    const result = await esbuild.build({
        absWorkingDir: web,
        entryPoints: ['src/main.js'],
        bundle: true,
        minify: true,
        format: 'iife',
        target: ['es2020'],
        platform: 'browser',
        write: false,
        // The generated code as made above, even in --check mode before it is on disk.
        plugins: [
            {
                name: 'generated',
                setup(build) {
                    const path = join(web, 'src', 'gen', 'stream_pb.js');
                    build.onResolve({ filter: /^\.\/gen\/stream_pb\.js$/ }, () => ({ path }));
                    build.onLoad({ filter: /[\\/]gen[\\/]stream_pb\.js$/ }, () => ({
                        contents: generated,
                        loader: 'js',
                        resolveDir: join(web, 'src', 'gen'),
                    }));
                },
            },
        ],
        // protobufjs (BSD-3-Clause) and long.js (Apache-2.0) travel with their notices:
        // protobufjs's licence file as a banner (its sources carry none), long.js's own.
        banner: { js: `/*! The wake viewer. Bundles protobufjs, whose licence follows.\n\n${license}*/` },
        legalComments: 'eof',
        charset: 'utf8',
        logLevel: 'warning',
    });
    return result.outputFiles[0].text;
}

async function css() {
    const source = readFileSync(join(web, 'src', 'viewer.css'), 'utf8');
    const result = await esbuild.transform(source, { loader: 'css', minify: true });
    return result.code;
}

const generated = await staticModule();
const outputs = [
    ['src/gen/stream_pb.js', generated],
    ['dist/index.html', readFileSync(join(web, 'src', 'index.html'), 'utf8')],
    ['dist/assets/viewer.js', await bundle(generated)],
    ['dist/assets/viewer.css', await css()],
];

let stale = 0;
for (const [path, text] of outputs) {
    const file = join(web, path);
    const current = existsSync(file) ? readFileSync(file, 'utf8') : null;
    if (current === text) continue;
    if (check) {
        console.error(`build.mjs: ${path} is not what the build makes of its sources`);
        ++stale;
        continue;
    }
    mkdirSync(dirname(file), { recursive: true });
    writeFileSync(file, text);
    console.log(`build.mjs: wrote ${path} (${Buffer.byteLength(text)} bytes)`);
}
if (stale > 0) process.exit(1);
