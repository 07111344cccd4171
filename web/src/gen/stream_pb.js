// Written by web/build.mjs from proto/wake/v1/stream.proto with protobufjs-cli's pbjs;
// do not edit: run `node build.mjs` in web/ after changing the .proto.
/*eslint-disable block-scoped-var, id-length, no-control-regex, no-magic-numbers, no-mixed-operators, no-prototype-builtins, no-redeclare, no-shadow, no-var, sort-vars, default-case, jsdoc/require-param*/
import $protobuf from "protobufjs/minimal.js";

const $Reader = $protobuf.Reader, $Writer = $protobuf.Writer, $util = $protobuf.util;
const $Object = $util.global.Object, $undefined = $util.global.undefined, $Error = $util.global.Error, $RangeError = $util.global.RangeError, $TypeError = $util.global.TypeError, $Array = $util.global.Array, $String = $util.global.String, $Number = $util.global.Number, $Boolean = $util.global.Boolean, $isFinite = $util.global.isFinite, $parseInt = $util.global.parseInt, $BigInt = $util.global.BigInt;

const $root = $protobuf.roots["default"] || ($protobuf.roots["default"] = {});

export const wake = $root.wake = (() => {

    const wake = {};

    wake.v1 = (function() {

        const v1 = {};

        v1.Encoding = (function() {
            const valuesById = $Object.create(null), values = $Object.create(valuesById);
            values[valuesById[0] = "ENCODING_FLOAT32"] = 0;
            values[valuesById[1] = "ENCODING_INT16"] = 1;
            values[valuesById[2] = "ENCODING_INT16_DELTA"] = 2;
            return values;
        })();

        v1.Mode = (function() {
            const valuesById = $Object.create(null), values = $Object.create(valuesById);
            values[valuesById[0] = "MODE_FRAMES"] = 0;
            values[valuesById[1] = "MODE_BIRTHS"] = 1;
            return values;
        })();

        v1.BirthEncoding = (function() {
            const valuesById = $Object.create(null), values = $Object.create(valuesById);
            values[valuesById[0] = "BIRTH_ENCODING_QUANTIZED"] = 0;
            values[valuesById[1] = "BIRTH_ENCODING_FLOAT32"] = 1;
            return values;
        })();

        v1.Emitter = (function() {
            const valuesById = $Object.create(null), values = $Object.create(valuesById);
            values[valuesById[0] = "EMITTER_SHIP_WAVE"] = 0;
            values[valuesById[1] = "EMITTER_BOW"] = 1;
            values[valuesById[2] = "EMITTER_STERN"] = 2;
            return values;
        })();

        v1.Subscribe = (function() {

            const Subscribe = function (properties) {
                this.vesselKeys = [];
                if (properties)
                    for (let keys = $Object.keys(properties), i = 0; i < keys.length; ++i)
                        if (properties[keys[i]] != null && keys[i] !== "__proto__")
                            this[keys[i]] = properties[keys[i]];
            };

            Subscribe.prototype.vesselKeys = $util.emptyArray;
            Subscribe.prototype.maxRateHz = 0;
            Subscribe.prototype.encoding = 0;
            Subscribe.prototype.resolutionM = null;
            Subscribe.prototype.includeParticles = false;
            Subscribe.prototype.mode = 0;

            let $oneOfFields;

            // Virtual OneOf for proto3 optional field
            $Object.defineProperty(Subscribe.prototype, "_resolutionM", {
                get: $util.oneOfGetter($oneOfFields = ["resolutionM"]),
                set: $util.oneOfSetter($oneOfFields)
            });

            Subscribe.create = function(properties) {
                return new Subscribe(properties);
            };

            Subscribe.encode = function (message, writer, _depth) {
                if (!writer)
                    writer = $Writer.create();
                if (_depth === $undefined)
                    _depth = 0;
                if (_depth > $util.recursionLimit)
                    throw $Error("max depth exceeded");
                if (message.vesselKeys != null && message.vesselKeys.length)
                    for (let i = 0; i < message.vesselKeys.length; ++i)
                        writer.uint32(10).string(message.vesselKeys[i]);
                if (message.maxRateHz != null && $Object.hasOwnProperty.call(message, "maxRateHz") && !$Object.is(message.maxRateHz, 0))
                    writer.uint32(17).double(message.maxRateHz);
                if (message.encoding != null && $Object.hasOwnProperty.call(message, "encoding") && message.encoding !== 0)
                    writer.uint32(24).int32(message.encoding);
                if (message.resolutionM != null && $Object.hasOwnProperty.call(message, "resolutionM"))
                    writer.uint32(37).float(message.resolutionM);
                if (message.includeParticles != null && $Object.hasOwnProperty.call(message, "includeParticles") && message.includeParticles !== false)
                    writer.uint32(40).bool(message.includeParticles);
                if (message.mode != null && $Object.hasOwnProperty.call(message, "mode") && message.mode !== 0)
                    writer.uint32(48).int32(message.mode);
                if (message.$unknowns != null && $Object.hasOwnProperty.call(message, "$unknowns"))
                    for (let i = 0; i < message.$unknowns.length; ++i)
                        writer.raw(message.$unknowns[i]);
                return writer;
            };

            Subscribe.encodeDelimited = function(message, writer) {
                return this.encode(message, (writer || $Writer.create()).fork()).ldelim();
            };

            Subscribe.decode = function (reader, length, _end, _depth, _target) {
                if (!(reader instanceof $Reader))
                    reader = $Reader.create(reader);
                if (_depth === $undefined)
                    _depth = 0;
                if (_depth > $Reader.recursionLimit)
                    throw $Error("max depth exceeded");
                let end, message, value;
                if (length === $undefined)
                    end = reader.len;
                else {
                    end = reader.pos + length;
                    if (end > reader.len)
                        throw $RangeError("index out of range");
                    length = reader.len;
                    reader.len = end;
                }
                message = _target || new $root.wake.v1.Subscribe();
                while (reader.pos < end) {
                    let start = reader.pos;
                    let tag = reader.tag();
                    if (tag === _end) {
                        _end = $undefined;
                        break;
                    }
                    let wireType = tag & 7;
                    switch (tag >>>= 3) {
                    case 1: {
                            if (wireType !== 2)
                                break;
                            if (!(message.vesselKeys && message.vesselKeys.length))
                                message.vesselKeys = [];
                            message.vesselKeys.push(reader.stringVerify());
                            continue;
                        }
                    case 2: {
                            if (wireType !== 1)
                                break;
                            if (!$Object.is(value = reader.double(), 0))
                                message.maxRateHz = value;
                            else
                                delete message.maxRateHz;
                            continue;
                        }
                    case 3: {
                            if (wireType !== 0)
                                break;
                            if (value = reader.int32())
                                message.encoding = value;
                            else
                                delete message.encoding;
                            continue;
                        }
                    case 4: {
                            if (wireType !== 5)
                                break;
                            message.resolutionM = reader.float();
                            message._resolutionM = "resolutionM";
                            continue;
                        }
                    case 5: {
                            if (wireType !== 0)
                                break;
                            if (value = reader.bool())
                                message.includeParticles = value;
                            else
                                delete message.includeParticles;
                            continue;
                        }
                    case 6: {
                            if (wireType !== 0)
                                break;
                            if (value = reader.int32())
                                message.mode = value;
                            else
                                delete message.mode;
                            continue;
                        }
                    }
                    reader.skipType(wireType, _depth, tag);
                    if (!reader.discardUnknown) {
                        $util.makeProp(message, "$unknowns", false);
                        (message.$unknowns || (message.$unknowns = [])).push(reader.raw(start, reader.pos));
                    }
                }
                if (length !== $undefined) {
                    if (reader.pos !== end)
                        throw $RangeError("index out of range");
                    reader.len = length;
                }
                if (_end !== $undefined)
                    throw $Error("missing end group");
                return message;
            };

            Subscribe.decodeDelimited = function(reader) {
                if (!(reader instanceof $Reader))
                    reader = new $Reader(reader);
                return this.decode(reader, reader.size());
            };

            Subscribe.fromObject = function (object, _depth) {
                if (object instanceof $root.wake.v1.Subscribe)
                    return object;
                if (!$util.isObject(object))
                    throw $TypeError(".wake.v1.Subscribe: object expected");
                if (_depth === $undefined)
                    _depth = 0;
                if (_depth > $util.recursionLimit)
                    throw $Error("max depth exceeded");
                let message = new $root.wake.v1.Subscribe();
                if (object.vesselKeys) {
                    if (!$Array.isArray(object.vesselKeys))
                        throw $TypeError(".wake.v1.Subscribe.vesselKeys: array expected");
                    message.vesselKeys = $Array(object.vesselKeys.length);
                    for (let i = 0; i < object.vesselKeys.length; ++i)
                        message.vesselKeys[i] = $String(object.vesselKeys[i]);
                }
                if (object.maxRateHz != null)
                    if (!$Object.is($Number(object.maxRateHz), 0))
                        message.maxRateHz = $Number(object.maxRateHz);
                if (object.encoding !== 0 && (typeof object.encoding !== "string" || $root.wake.v1.Encoding[object.encoding] !== 0))
                    switch (object.encoding) {
                    case "ENCODING_FLOAT32":
                    case 0:
                        message.encoding = 0;
                        break;
                    case "ENCODING_INT16":
                    case 1:
                        message.encoding = 1;
                        break;
                    case "ENCODING_INT16_DELTA":
                    case 2:
                        message.encoding = 2;
                        break;
                    default:
                        if (typeof object.encoding === "number" && (object.encoding | 0) === object.encoding)
                            message.encoding = object.encoding;
                    }
                if (object.resolutionM != null)
                    message.resolutionM = $Number(object.resolutionM);
                if (object.includeParticles != null)
                    if (object.includeParticles)
                        message.includeParticles = $Boolean(object.includeParticles);
                if (object.mode !== 0 && (typeof object.mode !== "string" || $root.wake.v1.Mode[object.mode] !== 0))
                    switch (object.mode) {
                    case "MODE_FRAMES":
                    case 0:
                        message.mode = 0;
                        break;
                    case "MODE_BIRTHS":
                    case 1:
                        message.mode = 1;
                        break;
                    default:
                        if (typeof object.mode === "number" && (object.mode | 0) === object.mode)
                            message.mode = object.mode;
                    }
                return message;
            };

            Subscribe.toObject = function (message, options, _depth) {
                if (!options)
                    options = {};
                if (_depth === $undefined)
                    _depth = 0;
                if (_depth > $util.recursionLimit)
                    throw $Error("max depth exceeded");
                let object = {};
                if (options.arrays || options.defaults)
                    object.vesselKeys = [];
                if (options.defaults) {
                    object.maxRateHz = 0;
                    object.encoding = options.enums === $String ? "ENCODING_FLOAT32" : 0;
                    object.includeParticles = false;
                    object.mode = options.enums === $String ? "MODE_FRAMES" : 0;
                }
                if (message.vesselKeys && message.vesselKeys.length) {
                    object.vesselKeys = $Array(message.vesselKeys.length);
                    for (let j = 0; j < message.vesselKeys.length; ++j)
                        object.vesselKeys[j] = message.vesselKeys[j];
                }
                if (message.maxRateHz != null && $Object.hasOwnProperty.call(message, "maxRateHz"))
                    object.maxRateHz = options.json && !$isFinite(message.maxRateHz) ? $String(message.maxRateHz) : message.maxRateHz;
                if (message.encoding != null && $Object.hasOwnProperty.call(message, "encoding"))
                    object.encoding = options.enums === $String ? $root.wake.v1.Encoding[message.encoding] === $undefined ? message.encoding : $root.wake.v1.Encoding[message.encoding] : message.encoding;
                if (message.resolutionM != null && $Object.hasOwnProperty.call(message, "resolutionM"))
                    object.resolutionM = options.json && !$isFinite(message.resolutionM) ? $String(message.resolutionM) : message.resolutionM;
                if (message.includeParticles != null && $Object.hasOwnProperty.call(message, "includeParticles"))
                    object.includeParticles = message.includeParticles;
                if (message.mode != null && $Object.hasOwnProperty.call(message, "mode"))
                    object.mode = options.enums === $String ? $root.wake.v1.Mode[message.mode] === $undefined ? message.mode : $root.wake.v1.Mode[message.mode] : message.mode;
                return object;
            };

            Subscribe.prototype.toJSON = function() {
                return Subscribe.toObject(this, $protobuf.util.toJSONOptions);
            };

            return Subscribe;
        })();

        v1.FleetState = (function() {

            const FleetState = function (properties) {
                this.vessels = [];
                if (properties)
                    for (let keys = $Object.keys(properties), i = 0; i < keys.length; ++i)
                        if (properties[keys[i]] != null && keys[i] !== "__proto__")
                            this[keys[i]] = properties[keys[i]];
            };

            FleetState.prototype.timeS = 0;
            FleetState.prototype.tick = $util.Long ? $util.Long.fromBits(0,0,true) : 0;
            FleetState.prototype.originLatDeg = 0;
            FleetState.prototype.originLonDeg = 0;
            FleetState.prototype.vessels = $util.emptyArray;

            FleetState.create = function(properties) {
                return new FleetState(properties);
            };

            FleetState.encode = function (message, writer, _depth) {
                if (!writer)
                    writer = $Writer.create();
                if (_depth === $undefined)
                    _depth = 0;
                if (_depth > $util.recursionLimit)
                    throw $Error("max depth exceeded");
                if (message.timeS != null && $Object.hasOwnProperty.call(message, "timeS") && !$Object.is(message.timeS, 0))
                    writer.uint32(9).double(message.timeS);
                if (message.tick != null && $Object.hasOwnProperty.call(message, "tick") && (typeof message.tick === "object" ? message.tick.low || message.tick.high : message.tick !== 0))
                    writer.uint32(16).uint64(message.tick);
                if (message.originLatDeg != null && $Object.hasOwnProperty.call(message, "originLatDeg") && !$Object.is(message.originLatDeg, 0))
                    writer.uint32(25).double(message.originLatDeg);
                if (message.originLonDeg != null && $Object.hasOwnProperty.call(message, "originLonDeg") && !$Object.is(message.originLonDeg, 0))
                    writer.uint32(33).double(message.originLonDeg);
                if (message.vessels != null && message.vessels.length)
                    for (let i = 0; i < message.vessels.length; ++i)
                        $root.wake.v1.FleetState.Vessel.encode(message.vessels[i], writer.uint32(42).fork(), _depth + 1).ldelim();
                if (message.$unknowns != null && $Object.hasOwnProperty.call(message, "$unknowns"))
                    for (let i = 0; i < message.$unknowns.length; ++i)
                        writer.raw(message.$unknowns[i]);
                return writer;
            };

            FleetState.encodeDelimited = function(message, writer) {
                return this.encode(message, (writer || $Writer.create()).fork()).ldelim();
            };

            FleetState.decode = function (reader, length, _end, _depth, _target) {
                if (!(reader instanceof $Reader))
                    reader = $Reader.create(reader);
                if (_depth === $undefined)
                    _depth = 0;
                if (_depth > $Reader.recursionLimit)
                    throw $Error("max depth exceeded");
                let end, message, value;
                if (length === $undefined)
                    end = reader.len;
                else {
                    end = reader.pos + length;
                    if (end > reader.len)
                        throw $RangeError("index out of range");
                    length = reader.len;
                    reader.len = end;
                }
                message = _target || new $root.wake.v1.FleetState();
                while (reader.pos < end) {
                    let start = reader.pos;
                    let tag = reader.tag();
                    if (tag === _end) {
                        _end = $undefined;
                        break;
                    }
                    let wireType = tag & 7;
                    switch (tag >>>= 3) {
                    case 1: {
                            if (wireType !== 1)
                                break;
                            if (!$Object.is(value = reader.double(), 0))
                                message.timeS = value;
                            else
                                delete message.timeS;
                            continue;
                        }
                    case 2: {
                            if (wireType !== 0)
                                break;
                            if (typeof (value = reader.uint64()) === "object" ? value.low || value.high : value !== 0)
                                message.tick = value;
                            else
                                delete message.tick;
                            continue;
                        }
                    case 3: {
                            if (wireType !== 1)
                                break;
                            if (!$Object.is(value = reader.double(), 0))
                                message.originLatDeg = value;
                            else
                                delete message.originLatDeg;
                            continue;
                        }
                    case 4: {
                            if (wireType !== 1)
                                break;
                            if (!$Object.is(value = reader.double(), 0))
                                message.originLonDeg = value;
                            else
                                delete message.originLonDeg;
                            continue;
                        }
                    case 5: {
                            if (wireType !== 2)
                                break;
                            if (!(message.vessels && message.vessels.length))
                                message.vessels = [];
                            message.vessels.push($root.wake.v1.FleetState.Vessel.decode(reader, reader.size(), $undefined, _depth + 1));
                            continue;
                        }
                    }
                    reader.skipType(wireType, _depth, tag);
                    if (!reader.discardUnknown) {
                        $util.makeProp(message, "$unknowns", false);
                        (message.$unknowns || (message.$unknowns = [])).push(reader.raw(start, reader.pos));
                    }
                }
                if (length !== $undefined) {
                    if (reader.pos !== end)
                        throw $RangeError("index out of range");
                    reader.len = length;
                }
                if (_end !== $undefined)
                    throw $Error("missing end group");
                return message;
            };

            FleetState.decodeDelimited = function(reader) {
                if (!(reader instanceof $Reader))
                    reader = new $Reader(reader);
                return this.decode(reader, reader.size());
            };

            FleetState.fromObject = function (object, _depth) {
                if (object instanceof $root.wake.v1.FleetState)
                    return object;
                if (!$util.isObject(object))
                    throw $TypeError(".wake.v1.FleetState: object expected");
                if (_depth === $undefined)
                    _depth = 0;
                if (_depth > $util.recursionLimit)
                    throw $Error("max depth exceeded");
                let message = new $root.wake.v1.FleetState();
                if (object.timeS != null)
                    if (!$Object.is($Number(object.timeS), 0))
                        message.timeS = $Number(object.timeS);
                if (object.tick != null)
                    if (typeof object.tick === "object" ? object.tick.low || object.tick.high : $Number(object.tick) !== 0)
                        if ($util.Long)
                            message.tick = $util.Long.fromValue(object.tick, true);
                        else if (typeof object.tick === "string")
                            message.tick = $parseInt(object.tick, 10);
                        else if (typeof object.tick === "number")
                            message.tick = object.tick;
                        else if (typeof object.tick === "object")
                            message.tick = new $util.LongBits(object.tick.low >>> 0, object.tick.high >>> 0).toNumber(true);
                if (object.originLatDeg != null)
                    if (!$Object.is($Number(object.originLatDeg), 0))
                        message.originLatDeg = $Number(object.originLatDeg);
                if (object.originLonDeg != null)
                    if (!$Object.is($Number(object.originLonDeg), 0))
                        message.originLonDeg = $Number(object.originLonDeg);
                if (object.vessels) {
                    if (!$Array.isArray(object.vessels))
                        throw $TypeError(".wake.v1.FleetState.vessels: array expected");
                    message.vessels = $Array(object.vessels.length);
                    for (let i = 0; i < object.vessels.length; ++i) {
                        if (!$util.isObject(object.vessels[i]))
                            throw $TypeError(".wake.v1.FleetState.vessels: object expected");
                        message.vessels[i] = $root.wake.v1.FleetState.Vessel.fromObject(object.vessels[i], _depth + 1);
                    }
                }
                return message;
            };

            FleetState.toObject = function (message, options, _depth) {
                if (!options)
                    options = {};
                if (_depth === $undefined)
                    _depth = 0;
                if (_depth > $util.recursionLimit)
                    throw $Error("max depth exceeded");
                let object = {};
                if (options.arrays || options.defaults)
                    object.vessels = [];
                if (options.defaults) {
                    object.timeS = 0;
                    if ($util.Long) {
                        let long = new $util.Long(0, 0, true);
                        object.tick = options.longs === $String ? long.toString() : options.longs === $Number ? long.toNumber() : typeof $BigInt !== "undefined" && options.longs === $BigInt ? long.toBigInt() : long;
                    } else
                        object.tick = options.longs === $String ? "0" : typeof $BigInt !== "undefined" && options.longs === $BigInt ? $BigInt("0") : 0;
                    object.originLatDeg = 0;
                    object.originLonDeg = 0;
                }
                if (message.timeS != null && $Object.hasOwnProperty.call(message, "timeS"))
                    object.timeS = options.json && !$isFinite(message.timeS) ? $String(message.timeS) : message.timeS;
                if (message.tick != null && $Object.hasOwnProperty.call(message, "tick"))
                    if (typeof $BigInt !== "undefined" && options.longs === $BigInt)
                        object.tick = typeof message.tick === "number" ? $BigInt(message.tick) : $util.Long.fromBits(message.tick.low >>> 0, message.tick.high >>> 0, true).toBigInt();
                    else if (typeof message.tick === "number")
                        object.tick = options.longs === $String ? $String(message.tick) : message.tick;
                    else
                        object.tick = options.longs === $String ? $util.Long.prototype.toString.call(message.tick) : options.longs === $Number ? new $util.LongBits(message.tick.low >>> 0, message.tick.high >>> 0).toNumber(true) : message.tick;
                if (message.originLatDeg != null && $Object.hasOwnProperty.call(message, "originLatDeg"))
                    object.originLatDeg = options.json && !$isFinite(message.originLatDeg) ? $String(message.originLatDeg) : message.originLatDeg;
                if (message.originLonDeg != null && $Object.hasOwnProperty.call(message, "originLonDeg"))
                    object.originLonDeg = options.json && !$isFinite(message.originLonDeg) ? $String(message.originLonDeg) : message.originLonDeg;
                if (message.vessels && message.vessels.length) {
                    object.vessels = $Array(message.vessels.length);
                    for (let j = 0; j < message.vessels.length; ++j)
                        object.vessels[j] = $root.wake.v1.FleetState.Vessel.toObject(message.vessels[j], options, _depth + 1);
                }
                return object;
            };

            FleetState.prototype.toJSON = function() {
                return FleetState.toObject(this, $protobuf.util.toJSONOptions);
            };

            FleetState.Vessel = (function() {

                const Vessel = function (properties) {
                    this.sources = [];
                    if (properties)
                        for (let keys = $Object.keys(properties), i = 0; i < keys.length; ++i)
                            if (properties[keys[i]] != null && keys[i] !== "__proto__")
                                this[keys[i]] = properties[keys[i]];
                };

                Vessel.prototype.key = "";
                Vessel.prototype.mmsi = 0;
                Vessel.prototype.name = "";
                Vessel.prototype.latDeg = null;
                Vessel.prototype.lonDeg = null;
                Vessel.prototype.eastM = null;
                Vessel.prototype.northM = null;
                Vessel.prototype.headingDeg = null;
                Vessel.prototype.speedKn = null;
                Vessel.prototype.lengthM = 0;
                Vessel.prototype.beamM = 0;
                Vessel.prototype.ageS = 0;
                Vessel.prototype.stale = false;
                Vessel.prototype.sources = $util.emptyArray;
                Vessel.prototype.emitting = false;
                Vessel.prototype.positionIsAntenna = false;

                let $oneOfFields;

                // Virtual OneOf for proto3 optional field
                $Object.defineProperty(Vessel.prototype, "_latDeg", {
                    get: $util.oneOfGetter($oneOfFields = ["latDeg"]),
                    set: $util.oneOfSetter($oneOfFields)
                });

                // Virtual OneOf for proto3 optional field
                $Object.defineProperty(Vessel.prototype, "_lonDeg", {
                    get: $util.oneOfGetter($oneOfFields = ["lonDeg"]),
                    set: $util.oneOfSetter($oneOfFields)
                });

                // Virtual OneOf for proto3 optional field
                $Object.defineProperty(Vessel.prototype, "_eastM", {
                    get: $util.oneOfGetter($oneOfFields = ["eastM"]),
                    set: $util.oneOfSetter($oneOfFields)
                });

                // Virtual OneOf for proto3 optional field
                $Object.defineProperty(Vessel.prototype, "_northM", {
                    get: $util.oneOfGetter($oneOfFields = ["northM"]),
                    set: $util.oneOfSetter($oneOfFields)
                });

                // Virtual OneOf for proto3 optional field
                $Object.defineProperty(Vessel.prototype, "_headingDeg", {
                    get: $util.oneOfGetter($oneOfFields = ["headingDeg"]),
                    set: $util.oneOfSetter($oneOfFields)
                });

                // Virtual OneOf for proto3 optional field
                $Object.defineProperty(Vessel.prototype, "_speedKn", {
                    get: $util.oneOfGetter($oneOfFields = ["speedKn"]),
                    set: $util.oneOfSetter($oneOfFields)
                });

                Vessel.create = function(properties) {
                    return new Vessel(properties);
                };

                Vessel.encode = function (message, writer, _depth) {
                    if (!writer)
                        writer = $Writer.create();
                    if (_depth === $undefined)
                        _depth = 0;
                    if (_depth > $util.recursionLimit)
                        throw $Error("max depth exceeded");
                    if (message.key != null && $Object.hasOwnProperty.call(message, "key") && message.key !== "")
                        writer.uint32(10).string(message.key);
                    if (message.mmsi != null && $Object.hasOwnProperty.call(message, "mmsi") && message.mmsi !== 0)
                        writer.uint32(16).uint32(message.mmsi);
                    if (message.name != null && $Object.hasOwnProperty.call(message, "name") && message.name !== "")
                        writer.uint32(26).string(message.name);
                    if (message.latDeg != null && $Object.hasOwnProperty.call(message, "latDeg"))
                        writer.uint32(33).double(message.latDeg);
                    if (message.lonDeg != null && $Object.hasOwnProperty.call(message, "lonDeg"))
                        writer.uint32(41).double(message.lonDeg);
                    if (message.eastM != null && $Object.hasOwnProperty.call(message, "eastM"))
                        writer.uint32(49).double(message.eastM);
                    if (message.northM != null && $Object.hasOwnProperty.call(message, "northM"))
                        writer.uint32(57).double(message.northM);
                    if (message.headingDeg != null && $Object.hasOwnProperty.call(message, "headingDeg"))
                        writer.uint32(65).double(message.headingDeg);
                    if (message.speedKn != null && $Object.hasOwnProperty.call(message, "speedKn"))
                        writer.uint32(73).double(message.speedKn);
                    if (message.lengthM != null && $Object.hasOwnProperty.call(message, "lengthM") && !$Object.is(message.lengthM, 0))
                        writer.uint32(81).double(message.lengthM);
                    if (message.beamM != null && $Object.hasOwnProperty.call(message, "beamM") && !$Object.is(message.beamM, 0))
                        writer.uint32(89).double(message.beamM);
                    if (message.ageS != null && $Object.hasOwnProperty.call(message, "ageS") && !$Object.is(message.ageS, 0))
                        writer.uint32(97).double(message.ageS);
                    if (message.stale != null && $Object.hasOwnProperty.call(message, "stale") && message.stale !== false)
                        writer.uint32(104).bool(message.stale);
                    if (message.sources != null && message.sources.length)
                        for (let i = 0; i < message.sources.length; ++i)
                            writer.uint32(114).string(message.sources[i]);
                    if (message.emitting != null && $Object.hasOwnProperty.call(message, "emitting") && message.emitting !== false)
                        writer.uint32(120).bool(message.emitting);
                    if (message.positionIsAntenna != null && $Object.hasOwnProperty.call(message, "positionIsAntenna") && message.positionIsAntenna !== false)
                        writer.uint32(128).bool(message.positionIsAntenna);
                    if (message.$unknowns != null && $Object.hasOwnProperty.call(message, "$unknowns"))
                        for (let i = 0; i < message.$unknowns.length; ++i)
                            writer.raw(message.$unknowns[i]);
                    return writer;
                };

                Vessel.encodeDelimited = function(message, writer) {
                    return this.encode(message, (writer || $Writer.create()).fork()).ldelim();
                };

                Vessel.decode = function (reader, length, _end, _depth, _target) {
                    if (!(reader instanceof $Reader))
                        reader = $Reader.create(reader);
                    if (_depth === $undefined)
                        _depth = 0;
                    if (_depth > $Reader.recursionLimit)
                        throw $Error("max depth exceeded");
                    let end, message, value;
                    if (length === $undefined)
                        end = reader.len;
                    else {
                        end = reader.pos + length;
                        if (end > reader.len)
                            throw $RangeError("index out of range");
                        length = reader.len;
                        reader.len = end;
                    }
                    message = _target || new $root.wake.v1.FleetState.Vessel();
                    while (reader.pos < end) {
                        let start = reader.pos;
                        let tag = reader.tag();
                        if (tag === _end) {
                            _end = $undefined;
                            break;
                        }
                        let wireType = tag & 7;
                        switch (tag >>>= 3) {
                        case 1: {
                                if (wireType !== 2)
                                    break;
                                if ((value = reader.stringVerify()).length)
                                    message.key = value;
                                else
                                    delete message.key;
                                continue;
                            }
                        case 2: {
                                if (wireType !== 0)
                                    break;
                                if (value = reader.uint32())
                                    message.mmsi = value;
                                else
                                    delete message.mmsi;
                                continue;
                            }
                        case 3: {
                                if (wireType !== 2)
                                    break;
                                if ((value = reader.stringVerify()).length)
                                    message.name = value;
                                else
                                    delete message.name;
                                continue;
                            }
                        case 4: {
                                if (wireType !== 1)
                                    break;
                                message.latDeg = reader.double();
                                message._latDeg = "latDeg";
                                continue;
                            }
                        case 5: {
                                if (wireType !== 1)
                                    break;
                                message.lonDeg = reader.double();
                                message._lonDeg = "lonDeg";
                                continue;
                            }
                        case 6: {
                                if (wireType !== 1)
                                    break;
                                message.eastM = reader.double();
                                message._eastM = "eastM";
                                continue;
                            }
                        case 7: {
                                if (wireType !== 1)
                                    break;
                                message.northM = reader.double();
                                message._northM = "northM";
                                continue;
                            }
                        case 8: {
                                if (wireType !== 1)
                                    break;
                                message.headingDeg = reader.double();
                                message._headingDeg = "headingDeg";
                                continue;
                            }
                        case 9: {
                                if (wireType !== 1)
                                    break;
                                message.speedKn = reader.double();
                                message._speedKn = "speedKn";
                                continue;
                            }
                        case 10: {
                                if (wireType !== 1)
                                    break;
                                if (!$Object.is(value = reader.double(), 0))
                                    message.lengthM = value;
                                else
                                    delete message.lengthM;
                                continue;
                            }
                        case 11: {
                                if (wireType !== 1)
                                    break;
                                if (!$Object.is(value = reader.double(), 0))
                                    message.beamM = value;
                                else
                                    delete message.beamM;
                                continue;
                            }
                        case 12: {
                                if (wireType !== 1)
                                    break;
                                if (!$Object.is(value = reader.double(), 0))
                                    message.ageS = value;
                                else
                                    delete message.ageS;
                                continue;
                            }
                        case 13: {
                                if (wireType !== 0)
                                    break;
                                if (value = reader.bool())
                                    message.stale = value;
                                else
                                    delete message.stale;
                                continue;
                            }
                        case 14: {
                                if (wireType !== 2)
                                    break;
                                if (!(message.sources && message.sources.length))
                                    message.sources = [];
                                message.sources.push(reader.stringVerify());
                                continue;
                            }
                        case 15: {
                                if (wireType !== 0)
                                    break;
                                if (value = reader.bool())
                                    message.emitting = value;
                                else
                                    delete message.emitting;
                                continue;
                            }
                        case 16: {
                                if (wireType !== 0)
                                    break;
                                if (value = reader.bool())
                                    message.positionIsAntenna = value;
                                else
                                    delete message.positionIsAntenna;
                                continue;
                            }
                        }
                        reader.skipType(wireType, _depth, tag);
                        if (!reader.discardUnknown) {
                            $util.makeProp(message, "$unknowns", false);
                            (message.$unknowns || (message.$unknowns = [])).push(reader.raw(start, reader.pos));
                        }
                    }
                    if (length !== $undefined) {
                        if (reader.pos !== end)
                            throw $RangeError("index out of range");
                        reader.len = length;
                    }
                    if (_end !== $undefined)
                        throw $Error("missing end group");
                    return message;
                };

                Vessel.decodeDelimited = function(reader) {
                    if (!(reader instanceof $Reader))
                        reader = new $Reader(reader);
                    return this.decode(reader, reader.size());
                };

                Vessel.fromObject = function (object, _depth) {
                    if (object instanceof $root.wake.v1.FleetState.Vessel)
                        return object;
                    if (!$util.isObject(object))
                        throw $TypeError(".wake.v1.FleetState.Vessel: object expected");
                    if (_depth === $undefined)
                        _depth = 0;
                    if (_depth > $util.recursionLimit)
                        throw $Error("max depth exceeded");
                    let message = new $root.wake.v1.FleetState.Vessel();
                    if (object.key != null)
                        if (typeof object.key !== "string" || object.key.length)
                            message.key = $String(object.key);
                    if (object.mmsi != null)
                        if ($Number(object.mmsi) !== 0)
                            message.mmsi = object.mmsi >>> 0;
                    if (object.name != null)
                        if (typeof object.name !== "string" || object.name.length)
                            message.name = $String(object.name);
                    if (object.latDeg != null)
                        message.latDeg = $Number(object.latDeg);
                    if (object.lonDeg != null)
                        message.lonDeg = $Number(object.lonDeg);
                    if (object.eastM != null)
                        message.eastM = $Number(object.eastM);
                    if (object.northM != null)
                        message.northM = $Number(object.northM);
                    if (object.headingDeg != null)
                        message.headingDeg = $Number(object.headingDeg);
                    if (object.speedKn != null)
                        message.speedKn = $Number(object.speedKn);
                    if (object.lengthM != null)
                        if (!$Object.is($Number(object.lengthM), 0))
                            message.lengthM = $Number(object.lengthM);
                    if (object.beamM != null)
                        if (!$Object.is($Number(object.beamM), 0))
                            message.beamM = $Number(object.beamM);
                    if (object.ageS != null)
                        if (!$Object.is($Number(object.ageS), 0))
                            message.ageS = $Number(object.ageS);
                    if (object.stale != null)
                        if (object.stale)
                            message.stale = $Boolean(object.stale);
                    if (object.sources) {
                        if (!$Array.isArray(object.sources))
                            throw $TypeError(".wake.v1.FleetState.Vessel.sources: array expected");
                        message.sources = $Array(object.sources.length);
                        for (let i = 0; i < object.sources.length; ++i)
                            message.sources[i] = $String(object.sources[i]);
                    }
                    if (object.emitting != null)
                        if (object.emitting)
                            message.emitting = $Boolean(object.emitting);
                    if (object.positionIsAntenna != null)
                        if (object.positionIsAntenna)
                            message.positionIsAntenna = $Boolean(object.positionIsAntenna);
                    return message;
                };

                Vessel.toObject = function (message, options, _depth) {
                    if (!options)
                        options = {};
                    if (_depth === $undefined)
                        _depth = 0;
                    if (_depth > $util.recursionLimit)
                        throw $Error("max depth exceeded");
                    let object = {};
                    if (options.arrays || options.defaults)
                        object.sources = [];
                    if (options.defaults) {
                        object.key = "";
                        object.mmsi = 0;
                        object.name = "";
                        object.lengthM = 0;
                        object.beamM = 0;
                        object.ageS = 0;
                        object.stale = false;
                        object.emitting = false;
                        object.positionIsAntenna = false;
                    }
                    if (message.key != null && $Object.hasOwnProperty.call(message, "key"))
                        object.key = message.key;
                    if (message.mmsi != null && $Object.hasOwnProperty.call(message, "mmsi"))
                        object.mmsi = message.mmsi;
                    if (message.name != null && $Object.hasOwnProperty.call(message, "name"))
                        object.name = message.name;
                    if (message.latDeg != null && $Object.hasOwnProperty.call(message, "latDeg"))
                        object.latDeg = options.json && !$isFinite(message.latDeg) ? $String(message.latDeg) : message.latDeg;
                    if (message.lonDeg != null && $Object.hasOwnProperty.call(message, "lonDeg"))
                        object.lonDeg = options.json && !$isFinite(message.lonDeg) ? $String(message.lonDeg) : message.lonDeg;
                    if (message.eastM != null && $Object.hasOwnProperty.call(message, "eastM"))
                        object.eastM = options.json && !$isFinite(message.eastM) ? $String(message.eastM) : message.eastM;
                    if (message.northM != null && $Object.hasOwnProperty.call(message, "northM"))
                        object.northM = options.json && !$isFinite(message.northM) ? $String(message.northM) : message.northM;
                    if (message.headingDeg != null && $Object.hasOwnProperty.call(message, "headingDeg"))
                        object.headingDeg = options.json && !$isFinite(message.headingDeg) ? $String(message.headingDeg) : message.headingDeg;
                    if (message.speedKn != null && $Object.hasOwnProperty.call(message, "speedKn"))
                        object.speedKn = options.json && !$isFinite(message.speedKn) ? $String(message.speedKn) : message.speedKn;
                    if (message.lengthM != null && $Object.hasOwnProperty.call(message, "lengthM"))
                        object.lengthM = options.json && !$isFinite(message.lengthM) ? $String(message.lengthM) : message.lengthM;
                    if (message.beamM != null && $Object.hasOwnProperty.call(message, "beamM"))
                        object.beamM = options.json && !$isFinite(message.beamM) ? $String(message.beamM) : message.beamM;
                    if (message.ageS != null && $Object.hasOwnProperty.call(message, "ageS"))
                        object.ageS = options.json && !$isFinite(message.ageS) ? $String(message.ageS) : message.ageS;
                    if (message.stale != null && $Object.hasOwnProperty.call(message, "stale"))
                        object.stale = message.stale;
                    if (message.sources && message.sources.length) {
                        object.sources = $Array(message.sources.length);
                        for (let j = 0; j < message.sources.length; ++j)
                            object.sources[j] = message.sources[j];
                    }
                    if (message.emitting != null && $Object.hasOwnProperty.call(message, "emitting"))
                        object.emitting = message.emitting;
                    if (message.positionIsAntenna != null && $Object.hasOwnProperty.call(message, "positionIsAntenna"))
                        object.positionIsAntenna = message.positionIsAntenna;
                    return object;
                };

                Vessel.prototype.toJSON = function() {
                    return Vessel.toObject(this, $protobuf.util.toJSONOptions);
                };

                return Vessel;
            })();

            return FleetState;
        })();

        v1.ParticleFrame = (function() {

            const ParticleFrame = function (properties) {
                this.vessels = [];
                if (properties)
                    for (let keys = $Object.keys(properties), i = 0; i < keys.length; ++i)
                        if (properties[keys[i]] != null && keys[i] !== "__proto__")
                            this[keys[i]] = properties[keys[i]];
            };

            ParticleFrame.prototype.tick = $util.Long ? $util.Long.fromBits(0,0,true) : 0;
            ParticleFrame.prototype.timeS = 0;
            ParticleFrame.prototype.vessels = $util.emptyArray;

            ParticleFrame.create = function(properties) {
                return new ParticleFrame(properties);
            };

            ParticleFrame.encode = function (message, writer, _depth) {
                if (!writer)
                    writer = $Writer.create();
                if (_depth === $undefined)
                    _depth = 0;
                if (_depth > $util.recursionLimit)
                    throw $Error("max depth exceeded");
                if (message.tick != null && $Object.hasOwnProperty.call(message, "tick") && (typeof message.tick === "object" ? message.tick.low || message.tick.high : message.tick !== 0))
                    writer.uint32(8).uint64(message.tick);
                if (message.timeS != null && $Object.hasOwnProperty.call(message, "timeS") && !$Object.is(message.timeS, 0))
                    writer.uint32(17).double(message.timeS);
                if (message.vessels != null && message.vessels.length)
                    for (let i = 0; i < message.vessels.length; ++i)
                        $root.wake.v1.ParticleFrame.VesselParticles.encode(message.vessels[i], writer.uint32(26).fork(), _depth + 1).ldelim();
                if (message.$unknowns != null && $Object.hasOwnProperty.call(message, "$unknowns"))
                    for (let i = 0; i < message.$unknowns.length; ++i)
                        writer.raw(message.$unknowns[i]);
                return writer;
            };

            ParticleFrame.encodeDelimited = function(message, writer) {
                return this.encode(message, (writer || $Writer.create()).fork()).ldelim();
            };

            ParticleFrame.decode = function (reader, length, _end, _depth, _target) {
                if (!(reader instanceof $Reader))
                    reader = $Reader.create(reader);
                if (_depth === $undefined)
                    _depth = 0;
                if (_depth > $Reader.recursionLimit)
                    throw $Error("max depth exceeded");
                let end, message, value;
                if (length === $undefined)
                    end = reader.len;
                else {
                    end = reader.pos + length;
                    if (end > reader.len)
                        throw $RangeError("index out of range");
                    length = reader.len;
                    reader.len = end;
                }
                message = _target || new $root.wake.v1.ParticleFrame();
                while (reader.pos < end) {
                    let start = reader.pos;
                    let tag = reader.tag();
                    if (tag === _end) {
                        _end = $undefined;
                        break;
                    }
                    let wireType = tag & 7;
                    switch (tag >>>= 3) {
                    case 1: {
                            if (wireType !== 0)
                                break;
                            if (typeof (value = reader.uint64()) === "object" ? value.low || value.high : value !== 0)
                                message.tick = value;
                            else
                                delete message.tick;
                            continue;
                        }
                    case 2: {
                            if (wireType !== 1)
                                break;
                            if (!$Object.is(value = reader.double(), 0))
                                message.timeS = value;
                            else
                                delete message.timeS;
                            continue;
                        }
                    case 3: {
                            if (wireType !== 2)
                                break;
                            if (!(message.vessels && message.vessels.length))
                                message.vessels = [];
                            message.vessels.push($root.wake.v1.ParticleFrame.VesselParticles.decode(reader, reader.size(), $undefined, _depth + 1));
                            continue;
                        }
                    }
                    reader.skipType(wireType, _depth, tag);
                    if (!reader.discardUnknown) {
                        $util.makeProp(message, "$unknowns", false);
                        (message.$unknowns || (message.$unknowns = [])).push(reader.raw(start, reader.pos));
                    }
                }
                if (length !== $undefined) {
                    if (reader.pos !== end)
                        throw $RangeError("index out of range");
                    reader.len = length;
                }
                if (_end !== $undefined)
                    throw $Error("missing end group");
                return message;
            };

            ParticleFrame.decodeDelimited = function(reader) {
                if (!(reader instanceof $Reader))
                    reader = new $Reader(reader);
                return this.decode(reader, reader.size());
            };

            ParticleFrame.fromObject = function (object, _depth) {
                if (object instanceof $root.wake.v1.ParticleFrame)
                    return object;
                if (!$util.isObject(object))
                    throw $TypeError(".wake.v1.ParticleFrame: object expected");
                if (_depth === $undefined)
                    _depth = 0;
                if (_depth > $util.recursionLimit)
                    throw $Error("max depth exceeded");
                let message = new $root.wake.v1.ParticleFrame();
                if (object.tick != null)
                    if (typeof object.tick === "object" ? object.tick.low || object.tick.high : $Number(object.tick) !== 0)
                        if ($util.Long)
                            message.tick = $util.Long.fromValue(object.tick, true);
                        else if (typeof object.tick === "string")
                            message.tick = $parseInt(object.tick, 10);
                        else if (typeof object.tick === "number")
                            message.tick = object.tick;
                        else if (typeof object.tick === "object")
                            message.tick = new $util.LongBits(object.tick.low >>> 0, object.tick.high >>> 0).toNumber(true);
                if (object.timeS != null)
                    if (!$Object.is($Number(object.timeS), 0))
                        message.timeS = $Number(object.timeS);
                if (object.vessels) {
                    if (!$Array.isArray(object.vessels))
                        throw $TypeError(".wake.v1.ParticleFrame.vessels: array expected");
                    message.vessels = $Array(object.vessels.length);
                    for (let i = 0; i < object.vessels.length; ++i) {
                        if (!$util.isObject(object.vessels[i]))
                            throw $TypeError(".wake.v1.ParticleFrame.vessels: object expected");
                        message.vessels[i] = $root.wake.v1.ParticleFrame.VesselParticles.fromObject(object.vessels[i], _depth + 1);
                    }
                }
                return message;
            };

            ParticleFrame.toObject = function (message, options, _depth) {
                if (!options)
                    options = {};
                if (_depth === $undefined)
                    _depth = 0;
                if (_depth > $util.recursionLimit)
                    throw $Error("max depth exceeded");
                let object = {};
                if (options.arrays || options.defaults)
                    object.vessels = [];
                if (options.defaults) {
                    if ($util.Long) {
                        let long = new $util.Long(0, 0, true);
                        object.tick = options.longs === $String ? long.toString() : options.longs === $Number ? long.toNumber() : typeof $BigInt !== "undefined" && options.longs === $BigInt ? long.toBigInt() : long;
                    } else
                        object.tick = options.longs === $String ? "0" : typeof $BigInt !== "undefined" && options.longs === $BigInt ? $BigInt("0") : 0;
                    object.timeS = 0;
                }
                if (message.tick != null && $Object.hasOwnProperty.call(message, "tick"))
                    if (typeof $BigInt !== "undefined" && options.longs === $BigInt)
                        object.tick = typeof message.tick === "number" ? $BigInt(message.tick) : $util.Long.fromBits(message.tick.low >>> 0, message.tick.high >>> 0, true).toBigInt();
                    else if (typeof message.tick === "number")
                        object.tick = options.longs === $String ? $String(message.tick) : message.tick;
                    else
                        object.tick = options.longs === $String ? $util.Long.prototype.toString.call(message.tick) : options.longs === $Number ? new $util.LongBits(message.tick.low >>> 0, message.tick.high >>> 0).toNumber(true) : message.tick;
                if (message.timeS != null && $Object.hasOwnProperty.call(message, "timeS"))
                    object.timeS = options.json && !$isFinite(message.timeS) ? $String(message.timeS) : message.timeS;
                if (message.vessels && message.vessels.length) {
                    object.vessels = $Array(message.vessels.length);
                    for (let j = 0; j < message.vessels.length; ++j)
                        object.vessels[j] = $root.wake.v1.ParticleFrame.VesselParticles.toObject(message.vessels[j], options, _depth + 1);
                }
                return object;
            };

            ParticleFrame.prototype.toJSON = function() {
                return ParticleFrame.toObject(this, $protobuf.util.toJSONOptions);
            };

            ParticleFrame.Run = (function() {

                const Run = function (properties) {
                    if (properties)
                        for (let keys = $Object.keys(properties), i = 0; i < keys.length; ++i)
                            if (properties[keys[i]] != null && keys[i] !== "__proto__")
                                this[keys[i]] = properties[keys[i]];
                };

                Run.prototype.emitter = 0;
                Run.prototype.count = 0;
                Run.prototype.ageS = 0;

                Run.create = function(properties) {
                    return new Run(properties);
                };

                Run.encode = function (message, writer, _depth) {
                    if (!writer)
                        writer = $Writer.create();
                    if (_depth === $undefined)
                        _depth = 0;
                    if (_depth > $util.recursionLimit)
                        throw $Error("max depth exceeded");
                    if (message.emitter != null && $Object.hasOwnProperty.call(message, "emitter") && message.emitter !== 0)
                        writer.uint32(8).int32(message.emitter);
                    if (message.count != null && $Object.hasOwnProperty.call(message, "count") && message.count !== 0)
                        writer.uint32(16).uint32(message.count);
                    if (message.ageS != null && $Object.hasOwnProperty.call(message, "ageS") && !$Object.is(message.ageS, 0))
                        writer.uint32(29).float(message.ageS);
                    if (message.$unknowns != null && $Object.hasOwnProperty.call(message, "$unknowns"))
                        for (let i = 0; i < message.$unknowns.length; ++i)
                            writer.raw(message.$unknowns[i]);
                    return writer;
                };

                Run.encodeDelimited = function(message, writer) {
                    return this.encode(message, (writer || $Writer.create()).fork()).ldelim();
                };

                Run.decode = function (reader, length, _end, _depth, _target) {
                    if (!(reader instanceof $Reader))
                        reader = $Reader.create(reader);
                    if (_depth === $undefined)
                        _depth = 0;
                    if (_depth > $Reader.recursionLimit)
                        throw $Error("max depth exceeded");
                    let end, message, value;
                    if (length === $undefined)
                        end = reader.len;
                    else {
                        end = reader.pos + length;
                        if (end > reader.len)
                            throw $RangeError("index out of range");
                        length = reader.len;
                        reader.len = end;
                    }
                    message = _target || new $root.wake.v1.ParticleFrame.Run();
                    while (reader.pos < end) {
                        let start = reader.pos;
                        let tag = reader.tag();
                        if (tag === _end) {
                            _end = $undefined;
                            break;
                        }
                        let wireType = tag & 7;
                        switch (tag >>>= 3) {
                        case 1: {
                                if (wireType !== 0)
                                    break;
                                if (value = reader.int32())
                                    message.emitter = value;
                                else
                                    delete message.emitter;
                                continue;
                            }
                        case 2: {
                                if (wireType !== 0)
                                    break;
                                if (value = reader.uint32())
                                    message.count = value;
                                else
                                    delete message.count;
                                continue;
                            }
                        case 3: {
                                if (wireType !== 5)
                                    break;
                                if (!$Object.is(value = reader.float(), 0))
                                    message.ageS = value;
                                else
                                    delete message.ageS;
                                continue;
                            }
                        }
                        reader.skipType(wireType, _depth, tag);
                        if (!reader.discardUnknown) {
                            $util.makeProp(message, "$unknowns", false);
                            (message.$unknowns || (message.$unknowns = [])).push(reader.raw(start, reader.pos));
                        }
                    }
                    if (length !== $undefined) {
                        if (reader.pos !== end)
                            throw $RangeError("index out of range");
                        reader.len = length;
                    }
                    if (_end !== $undefined)
                        throw $Error("missing end group");
                    return message;
                };

                Run.decodeDelimited = function(reader) {
                    if (!(reader instanceof $Reader))
                        reader = new $Reader(reader);
                    return this.decode(reader, reader.size());
                };

                Run.fromObject = function (object, _depth) {
                    if (object instanceof $root.wake.v1.ParticleFrame.Run)
                        return object;
                    if (!$util.isObject(object))
                        throw $TypeError(".wake.v1.ParticleFrame.Run: object expected");
                    if (_depth === $undefined)
                        _depth = 0;
                    if (_depth > $util.recursionLimit)
                        throw $Error("max depth exceeded");
                    let message = new $root.wake.v1.ParticleFrame.Run();
                    if (object.emitter !== 0 && (typeof object.emitter !== "string" || $root.wake.v1.Emitter[object.emitter] !== 0))
                        switch (object.emitter) {
                        case "EMITTER_SHIP_WAVE":
                        case 0:
                            message.emitter = 0;
                            break;
                        case "EMITTER_BOW":
                        case 1:
                            message.emitter = 1;
                            break;
                        case "EMITTER_STERN":
                        case 2:
                            message.emitter = 2;
                            break;
                        default:
                            if (typeof object.emitter === "number" && (object.emitter | 0) === object.emitter)
                                message.emitter = object.emitter;
                        }
                    if (object.count != null)
                        if ($Number(object.count) !== 0)
                            message.count = object.count >>> 0;
                    if (object.ageS != null)
                        if (!$Object.is($Number(object.ageS), 0))
                            message.ageS = $Number(object.ageS);
                    return message;
                };

                Run.toObject = function (message, options, _depth) {
                    if (!options)
                        options = {};
                    if (_depth === $undefined)
                        _depth = 0;
                    if (_depth > $util.recursionLimit)
                        throw $Error("max depth exceeded");
                    let object = {};
                    if (options.defaults) {
                        object.emitter = options.enums === $String ? "EMITTER_SHIP_WAVE" : 0;
                        object.count = 0;
                        object.ageS = 0;
                    }
                    if (message.emitter != null && $Object.hasOwnProperty.call(message, "emitter"))
                        object.emitter = options.enums === $String ? $root.wake.v1.Emitter[message.emitter] === $undefined ? message.emitter : $root.wake.v1.Emitter[message.emitter] : message.emitter;
                    if (message.count != null && $Object.hasOwnProperty.call(message, "count"))
                        object.count = message.count;
                    if (message.ageS != null && $Object.hasOwnProperty.call(message, "ageS"))
                        object.ageS = options.json && !$isFinite(message.ageS) ? $String(message.ageS) : message.ageS;
                    return object;
                };

                Run.prototype.toJSON = function() {
                    return Run.toObject(this, $protobuf.util.toJSONOptions);
                };

                return Run;
            })();

            ParticleFrame.VesselParticles = (function() {

                const VesselParticles = function (properties) {
                    this.runs = [];
                    if (properties)
                        for (let keys = $Object.keys(properties), i = 0; i < keys.length; ++i)
                            if (properties[keys[i]] != null && keys[i] !== "__proto__")
                                this[keys[i]] = properties[keys[i]];
                };

                VesselParticles.prototype.key = "";
                VesselParticles.prototype.encoding = 0;
                VesselParticles.prototype.originEastM = 0;
                VesselParticles.prototype.originNorthM = 0;
                VesselParticles.prototype.originUpM = 0;
                VesselParticles.prototype.resolutionM = 0;
                VesselParticles.prototype.positions = $util.newBuffer([]);
                VesselParticles.prototype.runs = $util.emptyArray;

                VesselParticles.create = function(properties) {
                    return new VesselParticles(properties);
                };

                VesselParticles.encode = function (message, writer, _depth) {
                    if (!writer)
                        writer = $Writer.create();
                    if (_depth === $undefined)
                        _depth = 0;
                    if (_depth > $util.recursionLimit)
                        throw $Error("max depth exceeded");
                    if (message.key != null && $Object.hasOwnProperty.call(message, "key") && message.key !== "")
                        writer.uint32(10).string(message.key);
                    if (message.encoding != null && $Object.hasOwnProperty.call(message, "encoding") && message.encoding !== 0)
                        writer.uint32(16).int32(message.encoding);
                    if (message.originEastM != null && $Object.hasOwnProperty.call(message, "originEastM") && !$Object.is(message.originEastM, 0))
                        writer.uint32(25).double(message.originEastM);
                    if (message.originNorthM != null && $Object.hasOwnProperty.call(message, "originNorthM") && !$Object.is(message.originNorthM, 0))
                        writer.uint32(33).double(message.originNorthM);
                    if (message.originUpM != null && $Object.hasOwnProperty.call(message, "originUpM") && !$Object.is(message.originUpM, 0))
                        writer.uint32(41).double(message.originUpM);
                    if (message.resolutionM != null && $Object.hasOwnProperty.call(message, "resolutionM") && !$Object.is(message.resolutionM, 0))
                        writer.uint32(53).float(message.resolutionM);
                    if (message.positions != null && $Object.hasOwnProperty.call(message, "positions") && message.positions.length)
                        writer.uint32(58).bytes(message.positions);
                    if (message.runs != null && message.runs.length)
                        for (let i = 0; i < message.runs.length; ++i)
                            $root.wake.v1.ParticleFrame.Run.encode(message.runs[i], writer.uint32(66).fork(), _depth + 1).ldelim();
                    if (message.$unknowns != null && $Object.hasOwnProperty.call(message, "$unknowns"))
                        for (let i = 0; i < message.$unknowns.length; ++i)
                            writer.raw(message.$unknowns[i]);
                    return writer;
                };

                VesselParticles.encodeDelimited = function(message, writer) {
                    return this.encode(message, (writer || $Writer.create()).fork()).ldelim();
                };

                VesselParticles.decode = function (reader, length, _end, _depth, _target) {
                    if (!(reader instanceof $Reader))
                        reader = $Reader.create(reader);
                    if (_depth === $undefined)
                        _depth = 0;
                    if (_depth > $Reader.recursionLimit)
                        throw $Error("max depth exceeded");
                    let end, message, value;
                    if (length === $undefined)
                        end = reader.len;
                    else {
                        end = reader.pos + length;
                        if (end > reader.len)
                            throw $RangeError("index out of range");
                        length = reader.len;
                        reader.len = end;
                    }
                    message = _target || new $root.wake.v1.ParticleFrame.VesselParticles();
                    while (reader.pos < end) {
                        let start = reader.pos;
                        let tag = reader.tag();
                        if (tag === _end) {
                            _end = $undefined;
                            break;
                        }
                        let wireType = tag & 7;
                        switch (tag >>>= 3) {
                        case 1: {
                                if (wireType !== 2)
                                    break;
                                if ((value = reader.stringVerify()).length)
                                    message.key = value;
                                else
                                    delete message.key;
                                continue;
                            }
                        case 2: {
                                if (wireType !== 0)
                                    break;
                                if (value = reader.int32())
                                    message.encoding = value;
                                else
                                    delete message.encoding;
                                continue;
                            }
                        case 3: {
                                if (wireType !== 1)
                                    break;
                                if (!$Object.is(value = reader.double(), 0))
                                    message.originEastM = value;
                                else
                                    delete message.originEastM;
                                continue;
                            }
                        case 4: {
                                if (wireType !== 1)
                                    break;
                                if (!$Object.is(value = reader.double(), 0))
                                    message.originNorthM = value;
                                else
                                    delete message.originNorthM;
                                continue;
                            }
                        case 5: {
                                if (wireType !== 1)
                                    break;
                                if (!$Object.is(value = reader.double(), 0))
                                    message.originUpM = value;
                                else
                                    delete message.originUpM;
                                continue;
                            }
                        case 6: {
                                if (wireType !== 5)
                                    break;
                                if (!$Object.is(value = reader.float(), 0))
                                    message.resolutionM = value;
                                else
                                    delete message.resolutionM;
                                continue;
                            }
                        case 7: {
                                if (wireType !== 2)
                                    break;
                                if ((value = reader.bytes()).length)
                                    message.positions = value;
                                else
                                    delete message.positions;
                                continue;
                            }
                        case 8: {
                                if (wireType !== 2)
                                    break;
                                if (!(message.runs && message.runs.length))
                                    message.runs = [];
                                message.runs.push($root.wake.v1.ParticleFrame.Run.decode(reader, reader.size(), $undefined, _depth + 1));
                                continue;
                            }
                        }
                        reader.skipType(wireType, _depth, tag);
                        if (!reader.discardUnknown) {
                            $util.makeProp(message, "$unknowns", false);
                            (message.$unknowns || (message.$unknowns = [])).push(reader.raw(start, reader.pos));
                        }
                    }
                    if (length !== $undefined) {
                        if (reader.pos !== end)
                            throw $RangeError("index out of range");
                        reader.len = length;
                    }
                    if (_end !== $undefined)
                        throw $Error("missing end group");
                    return message;
                };

                VesselParticles.decodeDelimited = function(reader) {
                    if (!(reader instanceof $Reader))
                        reader = new $Reader(reader);
                    return this.decode(reader, reader.size());
                };

                VesselParticles.fromObject = function (object, _depth) {
                    if (object instanceof $root.wake.v1.ParticleFrame.VesselParticles)
                        return object;
                    if (!$util.isObject(object))
                        throw $TypeError(".wake.v1.ParticleFrame.VesselParticles: object expected");
                    if (_depth === $undefined)
                        _depth = 0;
                    if (_depth > $util.recursionLimit)
                        throw $Error("max depth exceeded");
                    let message = new $root.wake.v1.ParticleFrame.VesselParticles();
                    if (object.key != null)
                        if (typeof object.key !== "string" || object.key.length)
                            message.key = $String(object.key);
                    if (object.encoding !== 0 && (typeof object.encoding !== "string" || $root.wake.v1.Encoding[object.encoding] !== 0))
                        switch (object.encoding) {
                        case "ENCODING_FLOAT32":
                        case 0:
                            message.encoding = 0;
                            break;
                        case "ENCODING_INT16":
                        case 1:
                            message.encoding = 1;
                            break;
                        case "ENCODING_INT16_DELTA":
                        case 2:
                            message.encoding = 2;
                            break;
                        default:
                            if (typeof object.encoding === "number" && (object.encoding | 0) === object.encoding)
                                message.encoding = object.encoding;
                        }
                    if (object.originEastM != null)
                        if (!$Object.is($Number(object.originEastM), 0))
                            message.originEastM = $Number(object.originEastM);
                    if (object.originNorthM != null)
                        if (!$Object.is($Number(object.originNorthM), 0))
                            message.originNorthM = $Number(object.originNorthM);
                    if (object.originUpM != null)
                        if (!$Object.is($Number(object.originUpM), 0))
                            message.originUpM = $Number(object.originUpM);
                    if (object.resolutionM != null)
                        if (!$Object.is($Number(object.resolutionM), 0))
                            message.resolutionM = $Number(object.resolutionM);
                    if (object.positions != null)
                        if (object.positions.length)
                            if (typeof object.positions === "string")
                                $util.base64.decode(object.positions, message.positions = $util.newBuffer($util.base64.length(object.positions)), 0);
                            else if (object.positions.length >= 0)
                                message.positions = object.positions;
                    if (object.runs) {
                        if (!$Array.isArray(object.runs))
                            throw $TypeError(".wake.v1.ParticleFrame.VesselParticles.runs: array expected");
                        message.runs = $Array(object.runs.length);
                        for (let i = 0; i < object.runs.length; ++i) {
                            if (!$util.isObject(object.runs[i]))
                                throw $TypeError(".wake.v1.ParticleFrame.VesselParticles.runs: object expected");
                            message.runs[i] = $root.wake.v1.ParticleFrame.Run.fromObject(object.runs[i], _depth + 1);
                        }
                    }
                    return message;
                };

                VesselParticles.toObject = function (message, options, _depth) {
                    if (!options)
                        options = {};
                    if (_depth === $undefined)
                        _depth = 0;
                    if (_depth > $util.recursionLimit)
                        throw $Error("max depth exceeded");
                    let object = {};
                    if (options.arrays || options.defaults)
                        object.runs = [];
                    if (options.defaults) {
                        object.key = "";
                        object.encoding = options.enums === $String ? "ENCODING_FLOAT32" : 0;
                        object.originEastM = 0;
                        object.originNorthM = 0;
                        object.originUpM = 0;
                        object.resolutionM = 0;
                        if (options.bytes === $String)
                            object.positions = "";
                        else {
                            object.positions = [];
                            if (options.bytes !== $Array)
                                object.positions = $util.newBuffer(object.positions);
                        }
                    }
                    if (message.key != null && $Object.hasOwnProperty.call(message, "key"))
                        object.key = message.key;
                    if (message.encoding != null && $Object.hasOwnProperty.call(message, "encoding"))
                        object.encoding = options.enums === $String ? $root.wake.v1.Encoding[message.encoding] === $undefined ? message.encoding : $root.wake.v1.Encoding[message.encoding] : message.encoding;
                    if (message.originEastM != null && $Object.hasOwnProperty.call(message, "originEastM"))
                        object.originEastM = options.json && !$isFinite(message.originEastM) ? $String(message.originEastM) : message.originEastM;
                    if (message.originNorthM != null && $Object.hasOwnProperty.call(message, "originNorthM"))
                        object.originNorthM = options.json && !$isFinite(message.originNorthM) ? $String(message.originNorthM) : message.originNorthM;
                    if (message.originUpM != null && $Object.hasOwnProperty.call(message, "originUpM"))
                        object.originUpM = options.json && !$isFinite(message.originUpM) ? $String(message.originUpM) : message.originUpM;
                    if (message.resolutionM != null && $Object.hasOwnProperty.call(message, "resolutionM"))
                        object.resolutionM = options.json && !$isFinite(message.resolutionM) ? $String(message.resolutionM) : message.resolutionM;
                    if (message.positions != null && $Object.hasOwnProperty.call(message, "positions"))
                        object.positions = options.bytes === $String ? $util.base64.encode(message.positions, 0, message.positions.length) : options.bytes === $Array ? $Array.prototype.slice.call(message.positions) : message.positions;
                    if (message.runs && message.runs.length) {
                        object.runs = $Array(message.runs.length);
                        for (let j = 0; j < message.runs.length; ++j)
                            object.runs[j] = $root.wake.v1.ParticleFrame.Run.toObject(message.runs[j], options, _depth + 1);
                    }
                    return object;
                };

                VesselParticles.prototype.toJSON = function() {
                    return VesselParticles.toObject(this, $protobuf.util.toJSONOptions);
                };

                return VesselParticles;
            })();

            return ParticleFrame;
        })();

        v1.BirthsFrame = (function() {

            const BirthsFrame = function (properties) {
                this.vessels = [];
                if (properties)
                    for (let keys = $Object.keys(properties), i = 0; i < keys.length; ++i)
                        if (properties[keys[i]] != null && keys[i] !== "__proto__")
                            this[keys[i]] = properties[keys[i]];
            };

            BirthsFrame.prototype.tick = $util.Long ? $util.Long.fromBits(0,0,true) : 0;
            BirthsFrame.prototype.timeS = 0;
            BirthsFrame.prototype.stepS = 0;
            BirthsFrame.prototype.liveSet = false;
            BirthsFrame.prototype.vessels = $util.emptyArray;

            BirthsFrame.create = function(properties) {
                return new BirthsFrame(properties);
            };

            BirthsFrame.encode = function (message, writer, _depth) {
                if (!writer)
                    writer = $Writer.create();
                if (_depth === $undefined)
                    _depth = 0;
                if (_depth > $util.recursionLimit)
                    throw $Error("max depth exceeded");
                if (message.tick != null && $Object.hasOwnProperty.call(message, "tick") && (typeof message.tick === "object" ? message.tick.low || message.tick.high : message.tick !== 0))
                    writer.uint32(8).uint64(message.tick);
                if (message.timeS != null && $Object.hasOwnProperty.call(message, "timeS") && !$Object.is(message.timeS, 0))
                    writer.uint32(17).double(message.timeS);
                if (message.stepS != null && $Object.hasOwnProperty.call(message, "stepS") && !$Object.is(message.stepS, 0))
                    writer.uint32(25).double(message.stepS);
                if (message.liveSet != null && $Object.hasOwnProperty.call(message, "liveSet") && message.liveSet !== false)
                    writer.uint32(32).bool(message.liveSet);
                if (message.vessels != null && message.vessels.length)
                    for (let i = 0; i < message.vessels.length; ++i)
                        $root.wake.v1.BirthsFrame.VesselBirths.encode(message.vessels[i], writer.uint32(42).fork(), _depth + 1).ldelim();
                if (message.$unknowns != null && $Object.hasOwnProperty.call(message, "$unknowns"))
                    for (let i = 0; i < message.$unknowns.length; ++i)
                        writer.raw(message.$unknowns[i]);
                return writer;
            };

            BirthsFrame.encodeDelimited = function(message, writer) {
                return this.encode(message, (writer || $Writer.create()).fork()).ldelim();
            };

            BirthsFrame.decode = function (reader, length, _end, _depth, _target) {
                if (!(reader instanceof $Reader))
                    reader = $Reader.create(reader);
                if (_depth === $undefined)
                    _depth = 0;
                if (_depth > $Reader.recursionLimit)
                    throw $Error("max depth exceeded");
                let end, message, value;
                if (length === $undefined)
                    end = reader.len;
                else {
                    end = reader.pos + length;
                    if (end > reader.len)
                        throw $RangeError("index out of range");
                    length = reader.len;
                    reader.len = end;
                }
                message = _target || new $root.wake.v1.BirthsFrame();
                while (reader.pos < end) {
                    let start = reader.pos;
                    let tag = reader.tag();
                    if (tag === _end) {
                        _end = $undefined;
                        break;
                    }
                    let wireType = tag & 7;
                    switch (tag >>>= 3) {
                    case 1: {
                            if (wireType !== 0)
                                break;
                            if (typeof (value = reader.uint64()) === "object" ? value.low || value.high : value !== 0)
                                message.tick = value;
                            else
                                delete message.tick;
                            continue;
                        }
                    case 2: {
                            if (wireType !== 1)
                                break;
                            if (!$Object.is(value = reader.double(), 0))
                                message.timeS = value;
                            else
                                delete message.timeS;
                            continue;
                        }
                    case 3: {
                            if (wireType !== 1)
                                break;
                            if (!$Object.is(value = reader.double(), 0))
                                message.stepS = value;
                            else
                                delete message.stepS;
                            continue;
                        }
                    case 4: {
                            if (wireType !== 0)
                                break;
                            if (value = reader.bool())
                                message.liveSet = value;
                            else
                                delete message.liveSet;
                            continue;
                        }
                    case 5: {
                            if (wireType !== 2)
                                break;
                            if (!(message.vessels && message.vessels.length))
                                message.vessels = [];
                            message.vessels.push($root.wake.v1.BirthsFrame.VesselBirths.decode(reader, reader.size(), $undefined, _depth + 1));
                            continue;
                        }
                    }
                    reader.skipType(wireType, _depth, tag);
                    if (!reader.discardUnknown) {
                        $util.makeProp(message, "$unknowns", false);
                        (message.$unknowns || (message.$unknowns = [])).push(reader.raw(start, reader.pos));
                    }
                }
                if (length !== $undefined) {
                    if (reader.pos !== end)
                        throw $RangeError("index out of range");
                    reader.len = length;
                }
                if (_end !== $undefined)
                    throw $Error("missing end group");
                return message;
            };

            BirthsFrame.decodeDelimited = function(reader) {
                if (!(reader instanceof $Reader))
                    reader = new $Reader(reader);
                return this.decode(reader, reader.size());
            };

            BirthsFrame.fromObject = function (object, _depth) {
                if (object instanceof $root.wake.v1.BirthsFrame)
                    return object;
                if (!$util.isObject(object))
                    throw $TypeError(".wake.v1.BirthsFrame: object expected");
                if (_depth === $undefined)
                    _depth = 0;
                if (_depth > $util.recursionLimit)
                    throw $Error("max depth exceeded");
                let message = new $root.wake.v1.BirthsFrame();
                if (object.tick != null)
                    if (typeof object.tick === "object" ? object.tick.low || object.tick.high : $Number(object.tick) !== 0)
                        if ($util.Long)
                            message.tick = $util.Long.fromValue(object.tick, true);
                        else if (typeof object.tick === "string")
                            message.tick = $parseInt(object.tick, 10);
                        else if (typeof object.tick === "number")
                            message.tick = object.tick;
                        else if (typeof object.tick === "object")
                            message.tick = new $util.LongBits(object.tick.low >>> 0, object.tick.high >>> 0).toNumber(true);
                if (object.timeS != null)
                    if (!$Object.is($Number(object.timeS), 0))
                        message.timeS = $Number(object.timeS);
                if (object.stepS != null)
                    if (!$Object.is($Number(object.stepS), 0))
                        message.stepS = $Number(object.stepS);
                if (object.liveSet != null)
                    if (object.liveSet)
                        message.liveSet = $Boolean(object.liveSet);
                if (object.vessels) {
                    if (!$Array.isArray(object.vessels))
                        throw $TypeError(".wake.v1.BirthsFrame.vessels: array expected");
                    message.vessels = $Array(object.vessels.length);
                    for (let i = 0; i < object.vessels.length; ++i) {
                        if (!$util.isObject(object.vessels[i]))
                            throw $TypeError(".wake.v1.BirthsFrame.vessels: object expected");
                        message.vessels[i] = $root.wake.v1.BirthsFrame.VesselBirths.fromObject(object.vessels[i], _depth + 1);
                    }
                }
                return message;
            };

            BirthsFrame.toObject = function (message, options, _depth) {
                if (!options)
                    options = {};
                if (_depth === $undefined)
                    _depth = 0;
                if (_depth > $util.recursionLimit)
                    throw $Error("max depth exceeded");
                let object = {};
                if (options.arrays || options.defaults)
                    object.vessels = [];
                if (options.defaults) {
                    if ($util.Long) {
                        let long = new $util.Long(0, 0, true);
                        object.tick = options.longs === $String ? long.toString() : options.longs === $Number ? long.toNumber() : typeof $BigInt !== "undefined" && options.longs === $BigInt ? long.toBigInt() : long;
                    } else
                        object.tick = options.longs === $String ? "0" : typeof $BigInt !== "undefined" && options.longs === $BigInt ? $BigInt("0") : 0;
                    object.timeS = 0;
                    object.stepS = 0;
                    object.liveSet = false;
                }
                if (message.tick != null && $Object.hasOwnProperty.call(message, "tick"))
                    if (typeof $BigInt !== "undefined" && options.longs === $BigInt)
                        object.tick = typeof message.tick === "number" ? $BigInt(message.tick) : $util.Long.fromBits(message.tick.low >>> 0, message.tick.high >>> 0, true).toBigInt();
                    else if (typeof message.tick === "number")
                        object.tick = options.longs === $String ? $String(message.tick) : message.tick;
                    else
                        object.tick = options.longs === $String ? $util.Long.prototype.toString.call(message.tick) : options.longs === $Number ? new $util.LongBits(message.tick.low >>> 0, message.tick.high >>> 0).toNumber(true) : message.tick;
                if (message.timeS != null && $Object.hasOwnProperty.call(message, "timeS"))
                    object.timeS = options.json && !$isFinite(message.timeS) ? $String(message.timeS) : message.timeS;
                if (message.stepS != null && $Object.hasOwnProperty.call(message, "stepS"))
                    object.stepS = options.json && !$isFinite(message.stepS) ? $String(message.stepS) : message.stepS;
                if (message.liveSet != null && $Object.hasOwnProperty.call(message, "liveSet"))
                    object.liveSet = message.liveSet;
                if (message.vessels && message.vessels.length) {
                    object.vessels = $Array(message.vessels.length);
                    for (let j = 0; j < message.vessels.length; ++j)
                        object.vessels[j] = $root.wake.v1.BirthsFrame.VesselBirths.toObject(message.vessels[j], options, _depth + 1);
                }
                return object;
            };

            BirthsFrame.prototype.toJSON = function() {
                return BirthsFrame.toObject(this, $protobuf.util.toJSONOptions);
            };

            BirthsFrame.VesselBirths = (function() {

                const VesselBirths = function (properties) {
                    this.runEmitters = [];
                    this.runCounts = [];
                    this.runAges = [];
                    if (properties)
                        for (let keys = $Object.keys(properties), i = 0; i < keys.length; ++i)
                            if (properties[keys[i]] != null && keys[i] !== "__proto__")
                                this[keys[i]] = properties[keys[i]];
                };

                VesselBirths.prototype.key = "";
                VesselBirths.prototype.encoding = 0;
                VesselBirths.prototype.resolutionM = 0;
                VesselBirths.prototype.liveSet = false;
                VesselBirths.prototype.runEmitters = $util.emptyArray;
                VesselBirths.prototype.runCounts = $util.emptyArray;
                VesselBirths.prototype.runAges = $util.emptyArray;
                VesselBirths.prototype.particles = $util.newBuffer([]);

                VesselBirths.create = function(properties) {
                    return new VesselBirths(properties);
                };

                VesselBirths.encode = function (message, writer, _depth) {
                    if (!writer)
                        writer = $Writer.create();
                    if (_depth === $undefined)
                        _depth = 0;
                    if (_depth > $util.recursionLimit)
                        throw $Error("max depth exceeded");
                    if (message.key != null && $Object.hasOwnProperty.call(message, "key") && message.key !== "")
                        writer.uint32(10).string(message.key);
                    if (message.encoding != null && $Object.hasOwnProperty.call(message, "encoding") && message.encoding !== 0)
                        writer.uint32(16).int32(message.encoding);
                    if (message.resolutionM != null && $Object.hasOwnProperty.call(message, "resolutionM") && !$Object.is(message.resolutionM, 0))
                        writer.uint32(29).float(message.resolutionM);
                    if (message.liveSet != null && $Object.hasOwnProperty.call(message, "liveSet") && message.liveSet !== false)
                        writer.uint32(32).bool(message.liveSet);
                    if (message.runEmitters != null && message.runEmitters.length)
                        writer.uint32(42).int32s(message.runEmitters);
                    if (message.runCounts != null && message.runCounts.length)
                        writer.uint32(50).uint32s(message.runCounts);
                    if (message.runAges != null && message.runAges.length)
                        writer.uint32(58).uint32s(message.runAges);
                    if (message.particles != null && $Object.hasOwnProperty.call(message, "particles") && message.particles.length)
                        writer.uint32(66).bytes(message.particles);
                    if (message.$unknowns != null && $Object.hasOwnProperty.call(message, "$unknowns"))
                        for (let i = 0; i < message.$unknowns.length; ++i)
                            writer.raw(message.$unknowns[i]);
                    return writer;
                };

                VesselBirths.encodeDelimited = function(message, writer) {
                    return this.encode(message, (writer || $Writer.create()).fork()).ldelim();
                };

                VesselBirths.decode = function (reader, length, _end, _depth, _target) {
                    if (!(reader instanceof $Reader))
                        reader = $Reader.create(reader);
                    if (_depth === $undefined)
                        _depth = 0;
                    if (_depth > $Reader.recursionLimit)
                        throw $Error("max depth exceeded");
                    let end, message, value;
                    if (length === $undefined)
                        end = reader.len;
                    else {
                        end = reader.pos + length;
                        if (end > reader.len)
                            throw $RangeError("index out of range");
                        length = reader.len;
                        reader.len = end;
                    }
                    message = _target || new $root.wake.v1.BirthsFrame.VesselBirths();
                    while (reader.pos < end) {
                        let start = reader.pos;
                        let tag = reader.tag();
                        if (tag === _end) {
                            _end = $undefined;
                            break;
                        }
                        let wireType = tag & 7;
                        switch (tag >>>= 3) {
                        case 1: {
                                if (wireType !== 2)
                                    break;
                                if ((value = reader.stringVerify()).length)
                                    message.key = value;
                                else
                                    delete message.key;
                                continue;
                            }
                        case 2: {
                                if (wireType !== 0)
                                    break;
                                if (value = reader.int32())
                                    message.encoding = value;
                                else
                                    delete message.encoding;
                                continue;
                            }
                        case 3: {
                                if (wireType !== 5)
                                    break;
                                if (!$Object.is(value = reader.float(), 0))
                                    message.resolutionM = value;
                                else
                                    delete message.resolutionM;
                                continue;
                            }
                        case 4: {
                                if (wireType !== 0)
                                    break;
                                if (value = reader.bool())
                                    message.liveSet = value;
                                else
                                    delete message.liveSet;
                                continue;
                            }
                        case 5: {
                                if (wireType === 2) {
                                    if (!(message.runEmitters && message.runEmitters.length))
                                        message.runEmitters = [];
                                    reader.int32s(message.runEmitters);
                                    continue;
                                }
                                if (wireType !== 0)
                                    break;
                                if (!(message.runEmitters && message.runEmitters.length))
                                    message.runEmitters = [];
                                message.runEmitters.push(reader.int32());
                                continue;
                            }
                        case 6: {
                                if (wireType === 2) {
                                    if (!(message.runCounts && message.runCounts.length))
                                        message.runCounts = [];
                                    reader.uint32s(message.runCounts);
                                    continue;
                                }
                                if (wireType !== 0)
                                    break;
                                if (!(message.runCounts && message.runCounts.length))
                                    message.runCounts = [];
                                message.runCounts.push(reader.uint32());
                                continue;
                            }
                        case 7: {
                                if (wireType === 2) {
                                    if (!(message.runAges && message.runAges.length))
                                        message.runAges = [];
                                    reader.uint32s(message.runAges);
                                    continue;
                                }
                                if (wireType !== 0)
                                    break;
                                if (!(message.runAges && message.runAges.length))
                                    message.runAges = [];
                                message.runAges.push(reader.uint32());
                                continue;
                            }
                        case 8: {
                                if (wireType !== 2)
                                    break;
                                if ((value = reader.bytes()).length)
                                    message.particles = value;
                                else
                                    delete message.particles;
                                continue;
                            }
                        }
                        reader.skipType(wireType, _depth, tag);
                        if (!reader.discardUnknown) {
                            $util.makeProp(message, "$unknowns", false);
                            (message.$unknowns || (message.$unknowns = [])).push(reader.raw(start, reader.pos));
                        }
                    }
                    if (length !== $undefined) {
                        if (reader.pos !== end)
                            throw $RangeError("index out of range");
                        reader.len = length;
                    }
                    if (_end !== $undefined)
                        throw $Error("missing end group");
                    return message;
                };

                VesselBirths.decodeDelimited = function(reader) {
                    if (!(reader instanceof $Reader))
                        reader = new $Reader(reader);
                    return this.decode(reader, reader.size());
                };

                VesselBirths.fromObject = function (object, _depth) {
                    if (object instanceof $root.wake.v1.BirthsFrame.VesselBirths)
                        return object;
                    if (!$util.isObject(object))
                        throw $TypeError(".wake.v1.BirthsFrame.VesselBirths: object expected");
                    if (_depth === $undefined)
                        _depth = 0;
                    if (_depth > $util.recursionLimit)
                        throw $Error("max depth exceeded");
                    let message = new $root.wake.v1.BirthsFrame.VesselBirths();
                    if (object.key != null)
                        if (typeof object.key !== "string" || object.key.length)
                            message.key = $String(object.key);
                    if (object.encoding !== 0 && (typeof object.encoding !== "string" || $root.wake.v1.BirthEncoding[object.encoding] !== 0))
                        switch (object.encoding) {
                        case "BIRTH_ENCODING_QUANTIZED":
                        case 0:
                            message.encoding = 0;
                            break;
                        case "BIRTH_ENCODING_FLOAT32":
                        case 1:
                            message.encoding = 1;
                            break;
                        default:
                            if (typeof object.encoding === "number" && (object.encoding | 0) === object.encoding)
                                message.encoding = object.encoding;
                        }
                    if (object.resolutionM != null)
                        if (!$Object.is($Number(object.resolutionM), 0))
                            message.resolutionM = $Number(object.resolutionM);
                    if (object.liveSet != null)
                        if (object.liveSet)
                            message.liveSet = $Boolean(object.liveSet);
                    if (object.runEmitters) {
                        if (!$Array.isArray(object.runEmitters))
                            throw $TypeError(".wake.v1.BirthsFrame.VesselBirths.runEmitters: array expected");
                        message.runEmitters = [];
                        for (let i = 0; i < object.runEmitters.length; ++i)
                            switch (object.runEmitters[i]) {
                            case "EMITTER_SHIP_WAVE":
                            case 0:
                                message.runEmitters[message.runEmitters.length] = 0;
                                break;
                            case "EMITTER_BOW":
                            case 1:
                                message.runEmitters[message.runEmitters.length] = 1;
                                break;
                            case "EMITTER_STERN":
                            case 2:
                                message.runEmitters[message.runEmitters.length] = 2;
                                break;
                            default:
                                if (typeof object.runEmitters[i] === "number" && (object.runEmitters[i] | 0) === object.runEmitters[i])
                                    message.runEmitters[message.runEmitters.length] = object.runEmitters[i];
                            }
                    }
                    if (object.runCounts) {
                        if (!$Array.isArray(object.runCounts))
                            throw $TypeError(".wake.v1.BirthsFrame.VesselBirths.runCounts: array expected");
                        message.runCounts = $Array(object.runCounts.length);
                        for (let i = 0; i < object.runCounts.length; ++i)
                            message.runCounts[i] = object.runCounts[i] >>> 0;
                    }
                    if (object.runAges) {
                        if (!$Array.isArray(object.runAges))
                            throw $TypeError(".wake.v1.BirthsFrame.VesselBirths.runAges: array expected");
                        message.runAges = $Array(object.runAges.length);
                        for (let i = 0; i < object.runAges.length; ++i)
                            message.runAges[i] = object.runAges[i] >>> 0;
                    }
                    if (object.particles != null)
                        if (object.particles.length)
                            if (typeof object.particles === "string")
                                $util.base64.decode(object.particles, message.particles = $util.newBuffer($util.base64.length(object.particles)), 0);
                            else if (object.particles.length >= 0)
                                message.particles = object.particles;
                    return message;
                };

                VesselBirths.toObject = function (message, options, _depth) {
                    if (!options)
                        options = {};
                    if (_depth === $undefined)
                        _depth = 0;
                    if (_depth > $util.recursionLimit)
                        throw $Error("max depth exceeded");
                    let object = {};
                    if (options.arrays || options.defaults) {
                        object.runEmitters = [];
                        object.runCounts = [];
                        object.runAges = [];
                    }
                    if (options.defaults) {
                        object.key = "";
                        object.encoding = options.enums === $String ? "BIRTH_ENCODING_QUANTIZED" : 0;
                        object.resolutionM = 0;
                        object.liveSet = false;
                        if (options.bytes === $String)
                            object.particles = "";
                        else {
                            object.particles = [];
                            if (options.bytes !== $Array)
                                object.particles = $util.newBuffer(object.particles);
                        }
                    }
                    if (message.key != null && $Object.hasOwnProperty.call(message, "key"))
                        object.key = message.key;
                    if (message.encoding != null && $Object.hasOwnProperty.call(message, "encoding"))
                        object.encoding = options.enums === $String ? $root.wake.v1.BirthEncoding[message.encoding] === $undefined ? message.encoding : $root.wake.v1.BirthEncoding[message.encoding] : message.encoding;
                    if (message.resolutionM != null && $Object.hasOwnProperty.call(message, "resolutionM"))
                        object.resolutionM = options.json && !$isFinite(message.resolutionM) ? $String(message.resolutionM) : message.resolutionM;
                    if (message.liveSet != null && $Object.hasOwnProperty.call(message, "liveSet"))
                        object.liveSet = message.liveSet;
                    if (message.runEmitters && message.runEmitters.length) {
                        object.runEmitters = $Array(message.runEmitters.length);
                        for (let j = 0; j < message.runEmitters.length; ++j)
                            object.runEmitters[j] = options.enums === $String ? $root.wake.v1.Emitter[message.runEmitters[j]] === $undefined ? message.runEmitters[j] : $root.wake.v1.Emitter[message.runEmitters[j]] : message.runEmitters[j];
                    }
                    if (message.runCounts && message.runCounts.length) {
                        object.runCounts = $Array(message.runCounts.length);
                        for (let j = 0; j < message.runCounts.length; ++j)
                            object.runCounts[j] = message.runCounts[j];
                    }
                    if (message.runAges && message.runAges.length) {
                        object.runAges = $Array(message.runAges.length);
                        for (let j = 0; j < message.runAges.length; ++j)
                            object.runAges[j] = message.runAges[j];
                    }
                    if (message.particles != null && $Object.hasOwnProperty.call(message, "particles"))
                        object.particles = options.bytes === $String ? $util.base64.encode(message.particles, 0, message.particles.length) : options.bytes === $Array ? $Array.prototype.slice.call(message.particles) : message.particles;
                    return object;
                };

                VesselBirths.prototype.toJSON = function() {
                    return VesselBirths.toObject(this, $protobuf.util.toJSONOptions);
                };

                return VesselBirths;
            })();

            return BirthsFrame;
        })();

        v1.ClientMessage = (function() {

            const ClientMessage = function (properties) {
                if (properties)
                    for (let keys = $Object.keys(properties), i = 0; i < keys.length; ++i)
                        if (properties[keys[i]] != null && keys[i] !== "__proto__")
                            this[keys[i]] = properties[keys[i]];
            };

            ClientMessage.prototype.subscribe = null;

            let $oneOfFields;

            $Object.defineProperty(ClientMessage.prototype, "message", {
                get: $util.oneOfGetter($oneOfFields = ["subscribe"]),
                set: $util.oneOfSetter($oneOfFields)
            });

            ClientMessage.create = function(properties) {
                return new ClientMessage(properties);
            };

            ClientMessage.encode = function (message, writer, _depth) {
                if (!writer)
                    writer = $Writer.create();
                if (_depth === $undefined)
                    _depth = 0;
                if (_depth > $util.recursionLimit)
                    throw $Error("max depth exceeded");
                if (message.subscribe != null && $Object.hasOwnProperty.call(message, "subscribe"))
                    $root.wake.v1.Subscribe.encode(message.subscribe, writer.uint32(10).fork(), _depth + 1).ldelim();
                if (message.$unknowns != null && $Object.hasOwnProperty.call(message, "$unknowns"))
                    for (let i = 0; i < message.$unknowns.length; ++i)
                        writer.raw(message.$unknowns[i]);
                return writer;
            };

            ClientMessage.encodeDelimited = function(message, writer) {
                return this.encode(message, (writer || $Writer.create()).fork()).ldelim();
            };

            ClientMessage.decode = function (reader, length, _end, _depth, _target) {
                if (!(reader instanceof $Reader))
                    reader = $Reader.create(reader);
                if (_depth === $undefined)
                    _depth = 0;
                if (_depth > $Reader.recursionLimit)
                    throw $Error("max depth exceeded");
                let end, message;
                if (length === $undefined)
                    end = reader.len;
                else {
                    end = reader.pos + length;
                    if (end > reader.len)
                        throw $RangeError("index out of range");
                    length = reader.len;
                    reader.len = end;
                }
                message = _target || new $root.wake.v1.ClientMessage();
                while (reader.pos < end) {
                    let start = reader.pos;
                    let tag = reader.tag();
                    if (tag === _end) {
                        _end = $undefined;
                        break;
                    }
                    let wireType = tag & 7;
                    switch (tag >>>= 3) {
                    case 1: {
                            if (wireType !== 2)
                                break;
                            message.subscribe = $root.wake.v1.Subscribe.decode(reader, reader.size(), $undefined, _depth + 1, message.subscribe);
                            message.message = "subscribe";
                            continue;
                        }
                    }
                    reader.skipType(wireType, _depth, tag);
                    if (!reader.discardUnknown) {
                        $util.makeProp(message, "$unknowns", false);
                        (message.$unknowns || (message.$unknowns = [])).push(reader.raw(start, reader.pos));
                    }
                }
                if (length !== $undefined) {
                    if (reader.pos !== end)
                        throw $RangeError("index out of range");
                    reader.len = length;
                }
                if (_end !== $undefined)
                    throw $Error("missing end group");
                return message;
            };

            ClientMessage.decodeDelimited = function(reader) {
                if (!(reader instanceof $Reader))
                    reader = new $Reader(reader);
                return this.decode(reader, reader.size());
            };

            ClientMessage.fromObject = function (object, _depth) {
                if (object instanceof $root.wake.v1.ClientMessage)
                    return object;
                if (!$util.isObject(object))
                    throw $TypeError(".wake.v1.ClientMessage: object expected");
                if (_depth === $undefined)
                    _depth = 0;
                if (_depth > $util.recursionLimit)
                    throw $Error("max depth exceeded");
                let message = new $root.wake.v1.ClientMessage();
                if (object.subscribe != null) {
                    if (!$util.isObject(object.subscribe))
                        throw $TypeError(".wake.v1.ClientMessage.subscribe: object expected");
                    message.subscribe = $root.wake.v1.Subscribe.fromObject(object.subscribe, _depth + 1);
                }
                return message;
            };

            ClientMessage.toObject = function (message, options, _depth) {
                if (!options)
                    options = {};
                if (_depth === $undefined)
                    _depth = 0;
                if (_depth > $util.recursionLimit)
                    throw $Error("max depth exceeded");
                let object = {};
                if (message.subscribe != null && $Object.hasOwnProperty.call(message, "subscribe")) {
                    object.subscribe = $root.wake.v1.Subscribe.toObject(message.subscribe, options, _depth + 1);
                    if (options.oneofs)
                        object.message = "subscribe";
                }
                return object;
            };

            ClientMessage.prototype.toJSON = function() {
                return ClientMessage.toObject(this, $protobuf.util.toJSONOptions);
            };

            return ClientMessage;
        })();

        v1.ServerMessage = (function() {

            const ServerMessage = function (properties) {
                if (properties)
                    for (let keys = $Object.keys(properties), i = 0; i < keys.length; ++i)
                        if (properties[keys[i]] != null && keys[i] !== "__proto__")
                            this[keys[i]] = properties[keys[i]];
            };

            ServerMessage.prototype.fleet = null;
            ServerMessage.prototype.particles = null;
            ServerMessage.prototype.births = null;

            let $oneOfFields;

            $Object.defineProperty(ServerMessage.prototype, "message", {
                get: $util.oneOfGetter($oneOfFields = ["fleet", "particles", "births"]),
                set: $util.oneOfSetter($oneOfFields)
            });

            ServerMessage.create = function(properties) {
                return new ServerMessage(properties);
            };

            ServerMessage.encode = function (message, writer, _depth) {
                if (!writer)
                    writer = $Writer.create();
                if (_depth === $undefined)
                    _depth = 0;
                if (_depth > $util.recursionLimit)
                    throw $Error("max depth exceeded");
                if (message.fleet != null && $Object.hasOwnProperty.call(message, "fleet"))
                    $root.wake.v1.FleetState.encode(message.fleet, writer.uint32(10).fork(), _depth + 1).ldelim();
                if (message.particles != null && $Object.hasOwnProperty.call(message, "particles"))
                    $root.wake.v1.ParticleFrame.encode(message.particles, writer.uint32(18).fork(), _depth + 1).ldelim();
                if (message.births != null && $Object.hasOwnProperty.call(message, "births"))
                    $root.wake.v1.BirthsFrame.encode(message.births, writer.uint32(26).fork(), _depth + 1).ldelim();
                if (message.$unknowns != null && $Object.hasOwnProperty.call(message, "$unknowns"))
                    for (let i = 0; i < message.$unknowns.length; ++i)
                        writer.raw(message.$unknowns[i]);
                return writer;
            };

            ServerMessage.encodeDelimited = function(message, writer) {
                return this.encode(message, (writer || $Writer.create()).fork()).ldelim();
            };

            ServerMessage.decode = function (reader, length, _end, _depth, _target) {
                if (!(reader instanceof $Reader))
                    reader = $Reader.create(reader);
                if (_depth === $undefined)
                    _depth = 0;
                if (_depth > $Reader.recursionLimit)
                    throw $Error("max depth exceeded");
                let end, message;
                if (length === $undefined)
                    end = reader.len;
                else {
                    end = reader.pos + length;
                    if (end > reader.len)
                        throw $RangeError("index out of range");
                    length = reader.len;
                    reader.len = end;
                }
                message = _target || new $root.wake.v1.ServerMessage();
                while (reader.pos < end) {
                    let start = reader.pos;
                    let tag = reader.tag();
                    if (tag === _end) {
                        _end = $undefined;
                        break;
                    }
                    let wireType = tag & 7;
                    switch (tag >>>= 3) {
                    case 1: {
                            if (wireType !== 2)
                                break;
                            message.fleet = $root.wake.v1.FleetState.decode(reader, reader.size(), $undefined, _depth + 1, message.fleet);
                            message.message = "fleet";
                            continue;
                        }
                    case 2: {
                            if (wireType !== 2)
                                break;
                            message.particles = $root.wake.v1.ParticleFrame.decode(reader, reader.size(), $undefined, _depth + 1, message.particles);
                            message.message = "particles";
                            continue;
                        }
                    case 3: {
                            if (wireType !== 2)
                                break;
                            message.births = $root.wake.v1.BirthsFrame.decode(reader, reader.size(), $undefined, _depth + 1, message.births);
                            message.message = "births";
                            continue;
                        }
                    }
                    reader.skipType(wireType, _depth, tag);
                    if (!reader.discardUnknown) {
                        $util.makeProp(message, "$unknowns", false);
                        (message.$unknowns || (message.$unknowns = [])).push(reader.raw(start, reader.pos));
                    }
                }
                if (length !== $undefined) {
                    if (reader.pos !== end)
                        throw $RangeError("index out of range");
                    reader.len = length;
                }
                if (_end !== $undefined)
                    throw $Error("missing end group");
                return message;
            };

            ServerMessage.decodeDelimited = function(reader) {
                if (!(reader instanceof $Reader))
                    reader = new $Reader(reader);
                return this.decode(reader, reader.size());
            };

            ServerMessage.fromObject = function (object, _depth) {
                if (object instanceof $root.wake.v1.ServerMessage)
                    return object;
                if (!$util.isObject(object))
                    throw $TypeError(".wake.v1.ServerMessage: object expected");
                if (_depth === $undefined)
                    _depth = 0;
                if (_depth > $util.recursionLimit)
                    throw $Error("max depth exceeded");
                let message = new $root.wake.v1.ServerMessage();
                if (object.fleet != null) {
                    if (!$util.isObject(object.fleet))
                        throw $TypeError(".wake.v1.ServerMessage.fleet: object expected");
                    message.fleet = $root.wake.v1.FleetState.fromObject(object.fleet, _depth + 1);
                }
                if (object.particles != null) {
                    if (!$util.isObject(object.particles))
                        throw $TypeError(".wake.v1.ServerMessage.particles: object expected");
                    message.particles = $root.wake.v1.ParticleFrame.fromObject(object.particles, _depth + 1);
                }
                if (object.births != null) {
                    if (!$util.isObject(object.births))
                        throw $TypeError(".wake.v1.ServerMessage.births: object expected");
                    message.births = $root.wake.v1.BirthsFrame.fromObject(object.births, _depth + 1);
                }
                return message;
            };

            ServerMessage.toObject = function (message, options, _depth) {
                if (!options)
                    options = {};
                if (_depth === $undefined)
                    _depth = 0;
                if (_depth > $util.recursionLimit)
                    throw $Error("max depth exceeded");
                let object = {};
                if (message.fleet != null && $Object.hasOwnProperty.call(message, "fleet")) {
                    object.fleet = $root.wake.v1.FleetState.toObject(message.fleet, options, _depth + 1);
                    if (options.oneofs)
                        object.message = "fleet";
                }
                if (message.particles != null && $Object.hasOwnProperty.call(message, "particles")) {
                    object.particles = $root.wake.v1.ParticleFrame.toObject(message.particles, options, _depth + 1);
                    if (options.oneofs)
                        object.message = "particles";
                }
                if (message.births != null && $Object.hasOwnProperty.call(message, "births")) {
                    object.births = $root.wake.v1.BirthsFrame.toObject(message.births, options, _depth + 1);
                    if (options.oneofs)
                        object.message = "births";
                }
                return object;
            };

            ServerMessage.prototype.toJSON = function() {
                return ServerMessage.toObject(this, $protobuf.util.toJSONOptions);
            };

            return ServerMessage;
        })();

        return v1;
    })();

    return wake;
})();

export {
  $root as default
};
