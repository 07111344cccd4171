// The wire messages of proto/wake/v1/stream.proto, through protobufjs: the code is what
// protobufjs's generator makes of the same .proto file the C++ side compiles
// (gen/stream_pb.js, written by build.mjs), so no copy of the schema is kept by hand.
//
// Field names are protobufjs's lowerCamelCase, those of protobuf's JSON mapping too, so a
// FleetState decoded from the stream and one read from /api/fleet are read alike. Optional
// fields that are absent read as null; uint64 fields as long.js Longs (varint.js, numberOf64).

import { wake } from './gen/stream_pb.js';

const v1 = wake.v1;
export const ServerMessage = v1.ServerMessage;
export const ClientMessage = v1.ClientMessage;
export const FleetState = v1.FleetState;
export const enums = {
    Mode: v1.Mode,
    Encoding: v1.Encoding,
    BirthEncoding: v1.BirthEncoding,
    Emitter: v1.Emitter,
};

/// Why a ServerMessage body was refused (the names of src/stream/wire.hpp's WireError).
export const MessageError = Object.freeze({
    unparseable: 'unparseable', // not a valid protobuf message
    unknownMessage: 'unknown_message', // parses, but no member of the oneof this page knows
});

/**
 * A ServerMessage body: {kind: 'fleet' | 'births' | 'particles', message: the member}, or
 * {error: MessageError}.
 */
export function decodeServerMessage(body) {
    let m;
    try {
        m = ServerMessage.decode(body);
    } catch {
        return { error: MessageError.unparseable };
    }
    const kind = m.message; // protobufjs names the oneof member that is set
    if (kind !== 'fleet' && kind !== 'births' && kind !== 'particles') {
        return { error: MessageError.unknownMessage };
    }
    return { kind, message: m[kind] };
}

/**
 * The one message the page sends, framed (size varint first): births mode, quantized launch
 * states (INT16 picks BIRTH_ENCODING_QUANTIZED) at `resolutionM`, every tick, every vessel.
 * include_particles is set so that a server predating births mode sends full frames instead,
 * which the page can tell by the messages that arrive (stream.proto, Mode).
 */
export function subscribeBytes(resolutionM = 0.05) {
    const message = ClientMessage.create({
        subscribe: {
            vesselKeys: [],
            maxRateHz: 0,
            encoding: enums.Encoding.ENCODING_INT16,
            resolutionM,
            includeParticles: true,
            mode: enums.Mode.MODE_BIRTHS,
        },
    });
    return ClientMessage.encodeDelimited(message).finish();
}

/// protobuf's canonical JSON of a FleetState (/api/fleet) as the stream's decoded FleetState,
/// or null where it does not convert.
export function fleetFromJson(json) {
    if (json === null || typeof json !== 'object') return null;
    try {
        return FleetState.fromObject(json);
    } catch {
        return null;
    }
}
